// security_problems: the checks DDS Security's builtin plugins make on a participant's own files,
// redone with OpenSSL so that a refusal can say which file and why (Fast DDS 2.9 logs only
// "validate_local_identity" or nothing for an expired certificate or an edited governance).
#include <openssl/bio.h>
#include <openssl/err.h>
#include <openssl/pem.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509_vfy.h>

#include <ctime>
#include <memory>

#include "seal/agents/deployment.hpp"

namespace seal::agents {

namespace {

template <class T, void (*Free)(T*)>
struct Deleter {
  void operator()(T* p) const { Free(p); }
};
using Bio = std::unique_ptr<BIO, Deleter<BIO, BIO_free_all>>;
using Cert = std::unique_ptr<X509, Deleter<X509, X509_free>>;
using Key = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY, EVP_PKEY_free>>;
using Store = std::unique_ptr<X509_STORE, Deleter<X509_STORE, X509_STORE_free>>;
using StoreCtx = std::unique_ptr<X509_STORE_CTX, Deleter<X509_STORE_CTX, X509_STORE_CTX_free>>;
using Pkcs7 = std::unique_ptr<PKCS7, Deleter<PKCS7, PKCS7_free>>;
using Crl = std::unique_ptr<X509_CRL, Deleter<X509_CRL, X509_CRL_free>>;

// OpenSSL's queued errors as one line (emptied), "" when none.
std::string openssl_errors() {
  std::string out;
  while (const unsigned long e = ERR_get_error()) {
    char buf[256];
    ERR_error_string_n(e, buf, sizeof buf);
    if (!out.empty()) out += "; ";
    out += buf;
  }
  return out;
}

Bio open_file(const std::filesystem::path& p) { return Bio(BIO_new_file(p.c_str(), "r")); }

Cert read_cert(const std::filesystem::path& p) {
  const Bio in = open_file(p);
  return Cert(in ? PEM_read_bio_X509(in.get(), nullptr, nullptr, nullptr) : nullptr);
}

// "2020-02-01 00:00:00 UTC" of an ASN.1 time.
std::string when(const ASN1_TIME* t) {
  std::tm tm{};
  if (ASN1_TIME_to_tm(t, &tm) != 1) return "an unreadable date";
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", &tm);
  return buf;
}

// A store holding the one CA certificate in `ca` (nullptr when it cannot be read).
Store ca_store(const std::filesystem::path& ca) {
  Cert c = read_cert(ca);
  if (!c) return nullptr;
  Store s(X509_STORE_new());
  if (!s || X509_STORE_add_cert(s.get(), c.get()) != 1) return nullptr;
  return s;
}

// The identity certificate: readable, inside its validity window, issued by the identity CA
// (checked apart from the dates, so that each problem is said once), matching the private key.
void check_identity(const SecurityFiles& f, std::vector<std::string>& out) {
  const std::string cert_name = "identity certificate " + f.identity_certificate.string();
  Cert cert = read_cert(f.identity_certificate);
  if (!cert) {
    out.push_back(cert_name + " is not a PEM X.509 certificate (" + openssl_errors() + ")");
    return;
  }
  if (X509_cmp_current_time(X509_get0_notAfter(cert.get())) < 0)
    out.push_back(cert_name + " has expired: it was valid until " +
                  when(X509_get0_notAfter(cert.get())));
  if (X509_cmp_current_time(X509_get0_notBefore(cert.get())) > 0)
    out.push_back(cert_name + " is not valid yet: it is valid from " +
                  when(X509_get0_notBefore(cert.get())) + " (is this host's clock right?)");
  Store store = ca_store(f.identity_ca);
  if (!store) {
    out.push_back("identity CA " + f.identity_ca.string() + " is not a PEM X.509 certificate");
  } else {
    StoreCtx ctx(X509_STORE_CTX_new());
    X509_STORE_CTX_init(ctx.get(), store.get(), cert.get(), nullptr);
    X509_STORE_CTX_set_flags(ctx.get(), X509_V_FLAG_NO_CHECK_TIME);
    if (X509_verify_cert(ctx.get()) != 1)
      out.push_back(cert_name + " was not issued by the identity CA " + f.identity_ca.string() +
                    " (" + X509_verify_cert_error_string(X509_STORE_CTX_get_error(ctx.get())) +
                    ")");
  }
  const Bio key_in = open_file(f.private_key);
  Key key(key_in ? PEM_read_bio_PrivateKey(key_in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!key)
    out.push_back("private key " + f.private_key.string() + " is not a PEM private key");
  else if (X509_check_private_key(cert.get(), key.get()) != 1)
    out.push_back("private key " + f.private_key.string() + " does not belong to " + cert_name);
  ERR_clear_error();
}

// A signed document (governance, permissions): S/MIME whose signature verifies against the
// permissions CA. PKCS7_verify checks the signer's chain and the digest of the signed text.
void check_signed(const std::filesystem::path& file, const std::string& what,
                  const std::filesystem::path& ca, std::vector<std::string>& out) {
  const Bio in = open_file(file);
  BIO* content = nullptr;
  Pkcs7 p7(in ? SMIME_read_PKCS7(in.get(), &content) : nullptr);
  const Bio content_owner(content);
  if (!p7) {
    out.push_back(what + " " + file.string() + " is not an S/MIME signed document (" +
                  openssl_errors() + ")");
    return;
  }
  Store store = ca_store(ca);
  if (!store) return;  // said by check_identity when it is the same CA; else below
  const Bio sink(BIO_new(BIO_s_mem()));
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content, sink.get(), PKCS7_TEXT) != 1)
    out.push_back(what + " " + file.string() +
                  ": its signature does not verify with the permissions CA " + ca.string() +
                  " (the text was edited after signing, or another CA signed it; openssl: " +
                  openssl_errors() + ")");
  ERR_clear_error();
}

// The revocation list: a PEM CRL signed by the identity CA, not past its next update, and not
// listing this participant's certificate.
void check_revocation(const SecurityFiles& f, std::vector<std::string>& out) {
  if (f.identity_crl.empty()) return;
  const std::string crl_name = "revocation list " + f.identity_crl.string();
  const Bio in = open_file(f.identity_crl);
  Crl crl(in ? PEM_read_bio_X509_CRL(in.get(), nullptr, nullptr, nullptr) : nullptr);
  if (!crl) {
    out.push_back(crl_name + " is not a PEM certificate revocation list (" + openssl_errors() +
                  ")");
    return;
  }
  Cert ca = read_cert(f.identity_ca);
  EVP_PKEY* ca_key = ca ? X509_get0_pubkey(ca.get()) : nullptr;
  if (ca_key == nullptr || X509_CRL_verify(crl.get(), ca_key) != 1) {
    out.push_back(crl_name + " is not signed by the identity CA " + f.identity_ca.string());
    ERR_clear_error();
    return;  // what it lists says nothing about this CA's certificates
  }
  const ASN1_TIME* next = X509_CRL_get0_nextUpdate(crl.get());
  if (next != nullptr && X509_cmp_current_time(next) < 0)
    out.push_back(crl_name + " is out of date: it was valid until " + when(next) +
                  " (run deploy/security/revoke.sh again and copy the new list to every host)");
  Cert cert = read_cert(f.identity_certificate);
  X509_REVOKED* entry = nullptr;
  if (cert && X509_CRL_get0_by_cert(crl.get(), &entry, cert.get()) == 1 && entry != nullptr)
    out.push_back("identity certificate " + f.identity_certificate.string() +
                  " is revoked: listed in " + f.identity_crl.string() + " since " +
                  when(X509_REVOKED_get0_revocationDate(entry)));
  ERR_clear_error();
}

}  // namespace

std::vector<std::string> security_problems(const SecurityFiles& files) {
  std::vector<std::string> out;
  check_identity(files, out);
  check_revocation(files, out);
  if (files.permissions_ca != files.identity_ca && !ca_store(files.permissions_ca))
    out.push_back("permissions CA " + files.permissions_ca.string() +
                  " is not a PEM X.509 certificate");
  check_signed(files.governance, "governance", files.permissions_ca, out);
  check_signed(files.permissions, "permissions", files.permissions_ca, out);
  ERR_clear_error();
  return out;
}

}  // namespace seal::agents
