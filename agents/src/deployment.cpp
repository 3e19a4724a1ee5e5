#include "seal/agents/deployment.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace seal::agents {

namespace {

// Four numbers 0..255 separated by single characters and nothing after them: what Fast DDS
// 2.9's IPLocator::setIPv4 accepts (parse_ipv4_endpoint adds that the separators are dots).
bool ipv4_numbers(const std::string& text) {
  std::stringstream ss(text);
  std::uint32_t a = 0, b = 0, c = 0, d = 0;
  char ch = 0;
  if (!(ss >> a >> ch >> b >> ch >> c >> ch >> d)) return false;
  if (a > 255 || b > 255 || c > 255 || d > 255) return false;
  return ss.rdbuf()->in_avail() == 0;
}

}  // namespace

Ipv4Endpoint parse_ipv4_endpoint(const std::string& text) {
  Ipv4Endpoint out;
  out.address = text;
  const auto colon = text.rfind(':');
  if (colon != std::string::npos) {
    out.address = text.substr(0, colon);
    const std::string port = text.substr(colon + 1);
    int value = 0;
    try {
      std::size_t used = 0;
      value = std::stoi(port, &used);
      if (used != port.size()) value = -1;
    } catch (const std::exception&) {
      value = -1;
    }
    if (value <= 0 || value > 65535) throw std::invalid_argument("bad port in '" + text + "'");
    out.port = static_cast<std::uint16_t>(value);
  }
  if (out.address.empty() || !ipv4_numbers(out.address) ||
      std::count(out.address.begin(), out.address.end(), '.') != 3) {
    throw std::invalid_argument("bad address '" + text + "' (expected IPv4[:port])");
  }
  return out;
}

SecurityFiles security_files_in(const std::filesystem::path& pki_dir, const std::string& identity) {
  SecurityFiles f;
  f.identity_ca = pki_dir / "ca.pem";
  f.permissions_ca = pki_dir / "ca.pem";
  f.governance = pki_dir / "governance.p7s";
  f.identity_certificate = pki_dir / identity / "cert.pem";
  f.private_key = pki_dir / identity / "key.pem";
  f.permissions = pki_dir / identity / "permissions.p7s";
  if (std::filesystem::exists(pki_dir / "crl.pem")) f.identity_crl = pki_dir / "crl.pem";
  return f;
}

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityFiles& files) {
  auto uri = [](const std::filesystem::path& p, const char* what) {
    if (p.empty()) throw std::invalid_argument(std::string("security: no ") + what + " file given");
    const std::filesystem::path abs = std::filesystem::absolute(p).lexically_normal();
    if (!std::filesystem::is_regular_file(abs)) {
      throw std::invalid_argument(std::string("security: ") + what + " file '" + abs.string() +
                                  "' does not exist (see deploy/security/make-pki.sh)");
    }
    return "file://" + abs.string();
  };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  std::vector<std::pair<std::string, std::string>> props = {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", uri(files.identity_ca, "identity CA")},
      {auth + "identity_certificate", uri(files.identity_certificate, "identity certificate")},
      {auth + "private_key", uri(files.private_key, "private key")},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", uri(files.permissions_ca, "permissions CA")},
      {access + "governance", uri(files.governance, "governance")},
      {access + "permissions", uri(files.permissions, "permissions")},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
  if (!files.identity_crl.empty())
    props.emplace_back(auth + "identity_crl", uri(files.identity_crl, "revocation list"));
  return props;
}

std::string agent_identity(const ScenarioConfig& config, Role role) {
  const AgentPlacement& self = role == Role::kRsu ? config.rsu.placement : config.vehicle.placement;
  if (!self.identity.empty()) return self.identity;
  return role == Role::kRsu ? "rsu" : "vehicle";
}

}  // namespace seal::agents
