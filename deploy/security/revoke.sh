#!/usr/bin/env bash
# Revokes identities of a make-pki.sh folder: writes PKI/crl.pem, a certificate revocation list
# signed by the CA that lists every identity named here and in earlier runs (kept in
# PKI/ca/revoked.txt). Agents and seal-launch pass PKI/crl.pem to DDS Security when it exists,
# so every participant refuses the revoked identities; copy the new crl.pem to every host.
#
#   revoke.sh --pki DIR NAME... [--days N]
#
# NAME is an identity folder (DIR/NAME/cert.pem). --days: how long the list is valid (default
# 30; seal-launch and the agents refuse an outdated list, so renew it before then by running
# revoke.sh again, with or without new names). Needs the CA key (DIR/ca/ca.key).
# Exit codes: 0 ok, 1 openssl failed, 2 usage.
set -euo pipefail

pki=""
days=30
names=()
while [ $# -gt 0 ]; do
  case "$1" in
    --pki) pki="${2:?--pki needs a folder}"; shift 2 ;;
    --days) days="${2:?--days needs a number}"; shift 2 ;;
    -h|--help) sed -n '2,12p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) echo "revoke: unknown option '$1' (see --help)" >&2; exit 2 ;;
    *) names+=("$1"); shift ;;
  esac
done
[ -n "$pki" ] || { echo "revoke: --pki DIR is required (see --help)" >&2; exit 2; }
[[ "$days" =~ ^[0-9]+$ ]] && [ "$days" -ge 1 ] || { echo "revoke: bad --days '$days'" >&2; exit 2; }
[ -f "$pki/ca.pem" ] && [ -f "$pki/ca/ca.key" ] ||
  { echo "revoke: $pki is not a make-pki.sh folder with its CA key (ca.pem, ca/ca.key)" >&2; exit 2; }
for n in "${names[@]}"; do
  [ -f "$pki/$n/cert.pem" ] || { echo "revoke: no identity '$n' ($pki/$n/cert.pem)" >&2; exit 2; }
done

list="$pki/ca/revoked.txt"  # one line per revoked certificate: serial, end date, when, subject
touch "$list"
now="$(date -u +%y%m%d%H%M%SZ)"
for n in "${names[@]}"; do
  serial="$(openssl x509 -in "$pki/$n/cert.pem" -noout -serial | sed 's/^serial=//')"
  grep -q "^$serial	" "$list" && continue
  end="$(date -u -d "$(openssl x509 -in "$pki/$n/cert.pem" -noout -enddate | sed 's/^notAfter=//')" +%y%m%d%H%M%SZ)"
  subject="$(openssl x509 -in "$pki/$n/cert.pem" -noout -subject -nameopt compat | sed 's/^subject=//')"
  printf '%s\t%s\t%s\t%s\n' "$serial" "$end" "$now" "$subject" >> "$list"
done

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
# openssl ca's database: R(evoked), end date, revocation date, serial, file, subject.
while IFS=$'\t' read -r serial end when subject; do
  printf 'R\t%s\t%s\t%s\tunknown\t%s\n' "$end" "$when" "$serial" "$subject"
done < "$list" > "$work/index.txt"
cat > "$work/ca.cnf" <<CNF
[ca]
default_ca = seal
[seal]
database = $work/index.txt
default_md = sha256
crlnumber = $work/crlnumber
CNF
printf '%04X\n' "$(wc -l < "$list")" > "$work/crlnumber"
openssl ca -gencrl -batch -config "$work/ca.cnf" -cert "$pki/ca.pem" -keyfile "$pki/ca/ca.key" \
  -crldays "$days" -out "$pki/crl.pem.new" 2> "$work/ca.log" || { cat "$work/ca.log" >&2; exit 1; }
mv "$pki/crl.pem.new" "$pki/crl.pem"
chmod 644 "$pki/crl.pem"
echo "revoke: $(wc -l < "$list") revoked identities in $pki/crl.pem (valid $days days)"
