// Deployment pieces that need no DDS: IPv4 endpoints as the scenario spells them, the layout of
// a DDS Security PKI folder, and the identity each agent uses in it. seal-launch checks a
// deployment with these before it starts anything; participant.cpp builds the QoS from them.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "seal/agents/scenario.hpp"

namespace seal::agents {

// Parses "IPv4[:port]": four dot-separated numbers 0..255 (as Fast DDS reads an IPv4 locator)
// and an optional port 1..65535. Throws std::invalid_argument.
struct Ipv4Endpoint {
  std::string address;
  std::uint16_t port = 0;  // 0 = not given
};
[[nodiscard]] Ipv4Endpoint parse_ipv4_endpoint(const std::string& text);

// DDS Security (OMG DDS Security 1.1 builtin plugins) files of one participant. All PEM / S/MIME
// files as written by deploy/security/make-pki.sh; paths are made absolute.
struct SecurityFiles {
  std::filesystem::path identity_ca;           // CA that signed every identity certificate
  std::filesystem::path identity_certificate;  // this participant's X.509 certificate
  std::filesystem::path private_key;           // its private key (PEM, unencrypted)
  std::filesystem::path permissions_ca;        // CA that signed governance and permissions
  std::filesystem::path governance;            // signed governance document (.p7s)
  std::filesystem::path permissions;           // signed permissions document (.p7s)
  std::filesystem::path identity_crl;          // revoked identities (PEM CRL); empty = none
};

// The files of identity `identity` in a make-pki.sh folder: ca.pem (identity and permissions
// CA), governance.p7s, <identity>/cert.pem, <identity>/key.pem, <identity>/permissions.p7s,
// and crl.pem when the folder has one (deploy/security/revoke.sh).
[[nodiscard]] SecurityFiles security_files_in(const std::filesystem::path& pki_dir,
                                              const std::string& identity);

// Fast DDS property (name, value) pairs enabling builtin.PKI-DH, builtin.Access-Permissions and
// builtin.AES-GCM-GMAC with `files` (file:// URIs of absolute paths). Throws
// std::invalid_argument naming the first file that does not exist.
[[nodiscard]] std::vector<std::pair<std::string, std::string>> security_properties(
    const SecurityFiles& files);

// What DDS Security would refuse in `files`, each problem one sentence naming its file: an
// identity certificate that is unreadable, expired or not yet valid, not issued by the identity
// CA, or not matching the private key, or listed in the revocation list; a revocation list not
// signed by the identity CA or out of date; a governance or permissions document whose S/MIME
// signature does not verify with the permissions CA. Empty when all pass (the permissions'
// grant itself, its subject and validity, is left to Fast DDS). Files must exist.
[[nodiscard]] std::vector<std::string> security_problems(const SecurityFiles& files);

enum class Role { kRsu, kVehicle };

// The DDS Security identity of an agent: rsu.identity / vehicle.identity, else "rsu" / "vehicle".
[[nodiscard]] std::string agent_identity(const ScenarioConfig& config, Role role);

}  // namespace seal::agents
