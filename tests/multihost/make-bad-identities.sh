#!/usr/bin/env bash
# Adds the identities the DDS Security negative tests need to a make-pki.sh folder PKI, all
# issued by PKI's own CA (so only the flaw named differs from a valid identity):
#   PKI/expired/       role rsu; its certificate was valid 2020-01-01 .. 2020-02-01 only
#   PKI/zoned/         role rsu on rt/seal/infra/camera, but only in DDS partition "zone-a"
#   TAMPERED/          ca.pem and the rsu identity of PKI with a governance.p7s whose signed
#                      text was edited after signing (allow_unauthenticated_participants true)
# Usage: make-bad-identities.sh PKI TAMPERED
set -euo pipefail
pki="${1:?usage: make-bad-identities.sh PKI TAMPERED}"
tampered="${2:?usage: make-bad-identities.sh PKI TAMPERED}"
[ -f "$pki/ca.pem" ] && [ -f "$pki/ca/ca.key" ] || { echo "no make-pki.sh folder at $pki" >&2; exit 2; }
work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT

# A key and a CSR for identity NAME in PKI/NAME.
new_key() {
  mkdir -p "$pki/$1"
  openssl ecparam -name prime256v1 -genkey -noout -out "$pki/$1/key.pem" 2> /dev/null
  openssl req -new -sha256 -key "$pki/$1/key.pem" -out "$work/$1.csr" -subj "/O=SEAL-V2X/CN=$1"
  printf 'basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$work/ext.cnf"
}

# Permissions of NAME (from its certificate's subject): publish and subscribe the camera topic,
# optionally only in partition $2; signed by the CA.
permissions() {
  local name="$1" partition="${2:-}" subject parts=""
  subject="$(openssl x509 -in "$pki/$name/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')"
  [ -n "$partition" ] && parts="<partitions><partition>$partition</partition></partitions>"
  cat > "$pki/$name/permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>$subject</subject_name>
      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2099-01-01T00:00:00</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish><topics><topic>rt/seal/infra/camera</topic></topics>$parts</publish>
        <subscribe><topics><topic>rt/seal/infra/camera</topic></topics>$parts</subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  openssl smime -sign -in "$pki/$name/permissions.xml" -text -out "$pki/$name/permissions.p7s" \
    -signer "$pki/ca.pem" -inkey "$pki/ca/ca.key"
}

# expired: openssl ca sets explicit past dates (x509 -req cannot).
new_key expired
mkdir -p "$work/newcerts"
: > "$work/index.txt"
echo 1000 > "$work/serial"
cat > "$work/ca.cnf" <<CNF
[ca]
default_ca = seal
[seal]
database = $work/index.txt
new_certs_dir = $work/newcerts
serial = $work/serial
default_md = sha256
policy = any
[any]
organizationName = supplied
commonName = supplied
CNF
openssl ca -batch -notext -config "$work/ca.cnf" -cert "$pki/ca.pem" -keyfile "$pki/ca/ca.key" \
  -in "$work/expired.csr" -out "$pki/expired/cert.pem" -extfile "$work/ext.cnf" \
  -startdate 20200101000000Z -enddate 20200201000000Z 2> "$work/ca.log" || { cat "$work/ca.log" >&2; exit 1; }
permissions expired

# zoned: a valid certificate; the partition rule is the only limit.
new_key zoned
openssl x509 -req -sha256 -in "$work/zoned.csr" -CA "$pki/ca.pem" -CAkey "$pki/ca/ca.key" \
  -set_serial 2000 -days 30 -extfile "$work/ext.cnf" -out "$pki/zoned/cert.pem" 2> /dev/null
permissions zoned zone-a

# tampered: the signed governance text changed after signing.
mkdir -p "$tampered/rsu"
cp "$pki/ca.pem" "$tampered/"
cp "$pki/rsu/cert.pem" "$pki/rsu/key.pem" "$pki/rsu/permissions.p7s" "$tampered/rsu/"
sed 's|<allow_unauthenticated_participants>false<|<allow_unauthenticated_participants>true<|' \
  "$pki/governance.p7s" > "$tampered/governance.p7s"
cmp -s "$pki/governance.p7s" "$tampered/governance.p7s" && { echo "governance edit did not apply" >&2; exit 1; }
echo "make-bad-identities: expired and zoned in $pki, tampered governance in $tampered"
