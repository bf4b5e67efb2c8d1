#!/usr/bin/env bash
# Generates tauguard's DDS Security credentials with openssl (docs/security.md):
#   - an identity CA and a permissions CA (ECDSA prime256v1, self-signed),
#   - one identity (certificate + private key) per process, signed by the identity CA,
#   - the governance and one permissions document per process, from the templates in
#     config/security/, signed (S/MIME) by the permissions CA.
#
#   scripts/make_security.sh [--with-test-identities] [--days N] OUTDIR
#
# OUTDIR afterwards (what --security OUTDIR / TAUGUARD_SECURITY_DIR reads):
#   identity_ca.pem  permissions_ca.pem  governance.p7s     every host needs these
#   <name>/cert.pem <name>/key.pem <name>/permissions.p7s   only the process <name> needs these
#   private/                                                the CA keys: keep them off the robot
# Identities: one per config/security/permissions/<name>.xml (sim_bridge, robot_bridge,
# collision_server, controller, monitor, operator, pingpong_ping, pingpong_pong), and with
# --with-test-identities also config/security/test/*.xml (intruder). An existing OUTDIR keeps
# its CAs (private/): re-run it after editing a template, and every document is signed again
# and every identity issued again by the same CAs.
# Nothing generated here belongs in git.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
templates="$root/config/security"

usage() { echo "usage: scripts/make_security.sh [--with-test-identities] [--days N] OUTDIR" >&2; exit 2; }
with_test=0
days=3650
out=""
while [ $# -gt 0 ]; do
  case "$1" in
    --with-test-identities) with_test=1 ;;
    --days) [ $# -ge 2 ] || usage; days="$2"; shift ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    -*) usage ;;
    *) [ -z "$out" ] || usage; out="$1" ;;
  esac
  shift
done
[ -n "$out" ] || usage
case "$days" in ''|*[!0-9]*) echo "make_security: --days must be a positive integer" >&2; exit 2 ;; esac
command -v openssl >/dev/null || { echo "make_security: openssl not found (scripts/bootstrap.sh installs it)" >&2; exit 1; }

umask 077
mkdir -p "$out/private"
out="$(cd "$out" && pwd)"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

# The subject of every certificate; the permissions documents name the same subject.
subject_of() { echo "/O=tauguard/CN=$1"; }
# Fast DDS compares the permissions' subject_name with the certificate's subject (RFC 2253
# order: the last RDN first).
subject_rfc2253() { echo "CN=$1,O=tauguard"; }

# A CA: reused when OUTDIR already has one, else a new self-signed ECDSA P-256 certificate.
make_ca() { # file-stem, common name
  local key="$out/private/$1_key.pem" cert="$out/$1.pem"
  if [ -s "$key" ] && [ -s "$cert" ]; then
    echo "make_security: reusing $1 ($cert)"
    return
  fi
  openssl ecparam -name prime256v1 -genkey -noout -out "$key"
  openssl req -x509 -new -sha256 -key "$key" -out "$cert" -days "$days" -subj "/O=tauguard/CN=$2" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature" 2>/dev/null
  chmod 644 "$cert"
  echo "make_security: new $1 ($cert)"
}
make_ca identity_ca "tauguard identity CA"
make_ca permissions_ca "tauguard permissions CA"

# S/MIME signature by the permissions CA, clear text (-text) as Fast DDS reads it.
sign() { # in, out
  openssl smime -sign -in "$1" -text -out "$2" -signer "$out/permissions_ca.pem" -inkey "$out/private/permissions_ca_key.pem"
  chmod 644 "$2"
}

sign "$templates/governance.xml" "$out/governance.p7s"

not_before="$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S)"
not_after="$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)"
printf 'basicConstraints=critical,CA:FALSE\nkeyUsage=critical,digitalSignature,keyAgreement\n' > "$tmp/identity.ext"

templates_list=("$templates"/permissions/*.xml)
[ "$with_test" = 1 ] && templates_list+=("$templates"/test/*.xml)
names=()
for t in "${templates_list[@]}"; do
  name="$(basename "$t" .xml)"
  dir="$out/$name"
  mkdir -p "$dir"
  # Identity: a fresh key, a certificate from the identity CA.
  openssl ecparam -name prime256v1 -genkey -noout -out "$dir/key.pem"
  openssl req -new -sha256 -key "$dir/key.pem" -subj "$(subject_of "$name")" -out "$tmp/$name.csr"
  openssl x509 -req -sha256 -in "$tmp/$name.csr" -CA "$out/identity_ca.pem" -CAkey "$out/private/identity_ca_key.pem" \
    -CAcreateserial -CAserial "$out/private/identity_ca.srl" -days "$days" -extfile "$tmp/identity.ext" -out "$dir/cert.pem" 2>/dev/null
  chmod 644 "$dir/cert.pem"
  # Permissions: the template with subject and validity, signed by the permissions CA.
  sed -e "s|@SUBJECT@|$(subject_rfc2253 "$name")|" -e "s|@NOT_BEFORE@|$not_before|" -e "s|@NOT_AFTER@|$not_after|" "$t" > "$dir/permissions.xml"
  chmod 644 "$dir/permissions.xml"
  sign "$dir/permissions.xml" "$dir/permissions.p7s"
  openssl verify -CAfile "$out/identity_ca.pem" "$dir/cert.pem" >/dev/null
  names+=("$name")
done

# Check what was written: every signature verifies against the permissions CA.
for f in "$out/governance.p7s" "$out"/*/permissions.p7s; do
  openssl smime -verify -in "$f" -text -CAfile "$out/permissions_ca.pem" -out /dev/null 2>/dev/null ||
    { echo "make_security: $f does not verify against the permissions CA" >&2; exit 1; }
done
echo "make_security: ${#names[@]} identities in $out: ${names[*]}"
