#!/usr/bin/env bash
# Creates the DDS Security material of a SEAL-V2X deployment with openssl:
#
#   make-pki.sh --out DIR [--agent NAME:ROLE]... [--days N] [--domains MIN-MAX] [--ca-name CN] [--force]
#
# Writes (ECDSA P-256 keys, ecdsa-with-SHA256 signatures, as Fast DDS PKI-DH expects):
#   DIR/ca.pem              CA certificate: identity CA and permissions CA of every participant
#   DIR/ca/ca.key           CA private key (keep it off the agents' hosts)
#   DIR/governance.xml/.p7s governance: every domain in MIN-MAX requires authentication and join
#                           access control; discovery, liveliness, metadata and payloads ENCRYPTed
#                           (AES-GCM-GMAC); read and write access control on every topic
#   DIR/NAME/cert.pem       identity certificate of agent NAME (subject CN=NAME,O=SEAL-V2X)
#   DIR/NAME/key.pem        its private key
#   DIR/NAME/permissions.xml/.p7s  what NAME may do, by ROLE:
#       rsu:     publish rt/seal/infra/{camera,descriptor,visual_tokens} and rt/seal/run_control;
#                subscribe rt/seal/run_control and rt/seal/vehicle/* (it may monitor the plans)
#       vehicle: publish rt/seal/vehicle/{planned_trajectory,ego_state} and rt/seal/run_control;
#                subscribe rt/seal/infra/* and rt/seal/run_control
#       none:    a valid identity allowed to join the domains but to use no topic
#   every other topic is denied (<default>DENY</default>).
# Governance and permissions are S/MIME-signed by the CA (openssl smime -sign -text).
# Default agents: rsu:rsu vehicle:vehicle. Default validity 3650 days, domains 0-232.
# A host running agent NAME needs: ca.pem, governance.p7s, NAME/cert.pem, NAME/key.pem,
# NAME/permissions.p7s (the scenario's security.pki points at the folder holding them).
# Exit codes: 0 ok, 1 openssl failed, 2 usage.
set -euo pipefail

out=""
agents=()
days=3650
domains="0-232"
ca_name="SEAL-V2X CA"
force=0
usage() { sed -n '2,30p' "$0" | sed 's/^# \{0,1\}//'; }
while [ $# -gt 0 ]; do
  case "$1" in
    --out) out="${2:?--out needs a folder}"; shift 2 ;;
    --agent) agents+=("${2:?--agent needs NAME:ROLE}"); shift 2 ;;
    --days) days="${2:?--days needs a number}"; shift 2 ;;
    --domains) domains="${2:?--domains needs MIN-MAX}"; shift 2 ;;
    --ca-name) ca_name="${2:?--ca-name needs a name}"; shift 2 ;;
    --force) force=1; shift ;;
    -h|--help) usage; exit 0 ;;
    *) echo "make-pki: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
[ -n "$out" ] || { echo "make-pki: --out DIR is required (see --help)" >&2; exit 2; }
[ ${#agents[@]} -gt 0 ] || agents=("rsu:rsu" "vehicle:vehicle")
[[ "$days" =~ ^[0-9]+$ ]] && [ "$days" -ge 1 ] || { echo "make-pki: bad --days '$days'" >&2; exit 2; }
[[ "$domains" =~ ^([0-9]+)-([0-9]+)$ ]] || { echo "make-pki: bad --domains '$domains' (MIN-MAX)" >&2; exit 2; }
dmin="${BASH_REMATCH[1]}"; dmax="${BASH_REMATCH[2]}"
[ "$dmin" -le "$dmax" ] && [ "$dmax" -le 232 ] || { echo "make-pki: bad --domains '$domains' (0 <= MIN <= MAX <= 232)" >&2; exit 2; }
for a in "${agents[@]}"; do
  [[ "$a" =~ ^[A-Za-z0-9_-]+:(rsu|vehicle|none)$ ]] || { echo "make-pki: bad --agent '$a' (NAME:rsu|vehicle|none)" >&2; exit 2; }
done
if [ -e "$out/ca.pem" ] && [ "$force" -eq 0 ]; then
  echo "make-pki: $out/ca.pem exists (use --force to replace the whole PKI)" >&2; exit 2
fi
command -v openssl > /dev/null || { echo "make-pki: openssl not found" >&2; exit 1; }

umask 077
mkdir -p "$out/ca"
trap 'echo "make-pki: openssl failed" >&2; exit 1' ERR
ssl() { openssl "$@" 2> "$out/ca/openssl.log" || { cat "$out/ca/openssl.log" >&2; return 1; }; }

# --- CA ---
ssl ecparam -name prime256v1 -genkey -noout -out "$out/ca/ca.key"
ssl req -new -x509 -sha256 -key "$out/ca/ca.key" -out "$out/ca.pem" -days "$days" \
  -subj "/C=DE/O=SEAL-V2X/CN=$ca_name" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
: > "$out/ca/index.txt"

sign() {  # sign IN.xml -> IN.p7s with the CA
  ssl smime -sign -in "$1.xml" -text -out "$1.p7s" -signer "$out/ca.pem" -inkey "$out/ca/ca.key"
}

not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
domains_xml="<domains><id_range><min>$dmin</min><max>$dmax</max></id_range></domains>"

# --- governance ---
cat > "$out/governance.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      $domains_xml
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>NONE</rtps_protection_kind>
      <topic_access_rules>
        <topic_rule>
          <topic_expression>*</topic_expression>
          <enable_discovery_protection>true</enable_discovery_protection>
          <enable_liveliness_protection>true</enable_liveliness_protection>
          <enable_read_access_control>true</enable_read_access_control>
          <enable_write_access_control>true</enable_write_access_control>
          <metadata_protection_kind>ENCRYPT</metadata_protection_kind>
          <data_protection_kind>ENCRYPT</data_protection_kind>
        </topic_rule>
      </topic_access_rules>
    </domain_rule>
  </domain_access_rules>
</dds>
XML
sign "$out/governance"

topics_xml() { local t; printf '<topics>'; for t in "$@"; do printf '<topic>%s</topic>' "$t"; done; printf '</topics>'; }

# --- identities and permissions ---
serial=1
for a in "${agents[@]}"; do
  name="${a%%:*}"; role="${a##*:}"
  dir="$out/$name"
  mkdir -p "$dir"
  serial=$((serial + 1))
  ssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  ssl req -new -sha256 -key "$dir/key.pem" -out "$dir/cert.csr" -subj "/O=SEAL-V2X/CN=$name"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$dir/ext.cnf"
  ssl x509 -req -sha256 -in "$dir/cert.csr" -CA "$out/ca.pem" -CAkey "$out/ca/ca.key" -set_serial "$serial" \
    -days "$days" -extfile "$dir/ext.cnf" -out "$dir/cert.pem"
  rm -f "$dir/cert.csr" "$dir/ext.cnf"
  subject="$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  case "$role" in
    rsu)
      pub=(rt/seal/infra/camera rt/seal/infra/descriptor rt/seal/infra/visual_tokens rt/seal/run_control)
      sub=(rt/seal/run_control "rt/seal/vehicle/*") ;;
    vehicle)
      pub=(rt/seal/vehicle/planned_trajectory rt/seal/vehicle/ego_state rt/seal/run_control)
      sub=("rt/seal/infra/*" rt/seal/run_control) ;;
    none)
      pub=(); sub=() ;;
  esac
  rule=""
  [ ${#pub[@]} -gt 0 ] && rule+="<publish>$(topics_xml "${pub[@]}")</publish>"
  [ ${#sub[@]} -gt 0 ] && rule+="<subscribe>$(topics_xml "${sub[@]}")</subscribe>"
  cat > "$dir/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity>
        <not_before>$not_before</not_before>
        <not_after>$not_after</not_after>
      </validity>
      <allow_rule>
        $domains_xml
        $rule
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$dir/permissions"
  chmod 600 "$dir/key.pem"
  chmod 644 "$dir/cert.pem" "$dir/permissions.xml" "$dir/permissions.p7s"
  chmod 755 "$dir"
done
rm -f "$out/ca/openssl.log" "$out/ca/index.txt"
chmod 755 "$out"
chmod 644 "$out/ca.pem" "$out/governance.xml" "$out/governance.p7s"
echo "make-pki: CA, governance and ${#agents[@]} identities in $out"
