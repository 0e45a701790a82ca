#!/usr/bin/env bash
# Writes a throw-away certificate authority and certificates for tests and the demo (docs/security.md):
#   scripts/dev-certs.sh DIR [CLIENT_NAME]
# DIR/ca.pem            the CA (self-signed; its key ca.key stays beside it, so more certificates can be signed)
# DIR/server.pem/.key   the server's certificate, for 127.0.0.1 and localhost (subjectAltName), serverAuth
# DIR/client.pem/.key   a client certificate (clientAuth) whose common name is CLIENT_NAME (default
#                       fleetslam-client): the identity a mutual-TLS server looks up in its tokens file
# ECDSA P-256 keys, valid for DEV_CERTS_DAYS days (default 825). Never use these in production: the CA key is a
# plain file next to the certificates. Needs the openssl command-line tool (Debian package openssl).
set -euo pipefail
if [[ $# -lt 1 || $# -gt 2 || "$1" == -h || "$1" == --help ]]; then
  sed -n '2,/^set -euo/p' "$0" | sed '$d; s/^# \{0,1\}//'
  [[ $# -ge 1 && ( "$1" == -h || "$1" == --help ) ]] && exit 0
  exit 2
fi
command -v openssl >/dev/null 2>&1 || { echo "dev-certs: openssl not found (apt-get install openssl)" >&2; exit 1; }
dir=$1
client_name=${2:-fleetslam-client}
days=${DEV_CERTS_DAYS:-825}
mkdir -p "$dir"
cd "$dir"
umask 077
work=$(mktemp -d "./.dev-certs.XXXXXX")
trap 'rm -rf "$work"' EXIT
quiet() { "$@" >"$work/openssl.log" 2>&1 || { cat "$work/openssl.log" >&2; echo "dev-certs: failed: $*" >&2; exit 1; }; }
key() { quiet openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1"; }

key ca.key
quiet openssl req -x509 -new -key ca.key -out ca.pem -days "$days" -subj "/CN=fleetslam dev CA" \
  -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign"

sign() {  # sign NAME SUBJECT EXTENSIONS
  key "$1.key"
  quiet openssl req -new -key "$1.key" -out "$work/$1.csr" -subj "$2"
  printf '%b\n' "$3" >"$work/$1.ext"
  quiet openssl x509 -req -in "$work/$1.csr" -CA ca.pem -CAkey ca.key -CAcreateserial -CAserial "$work/ca.srl" \
    -out "$1.pem" -days "$days" -extfile "$work/$1.ext"
}
sign server "/CN=localhost" \
  "basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature\nextendedKeyUsage=serverAuth\nsubjectAltName=IP:127.0.0.1,DNS:localhost"
sign client "/CN=$client_name" \
  "basicConstraints=CA:FALSE\nkeyUsage=critical,digitalSignature\nextendedKeyUsage=clientAuth"
chmod 644 ca.pem server.pem client.pem
echo "dev-certs: wrote $(pwd)/{ca.pem,server.pem,server.key,client.pem,client.key} (client CN=$client_name; CA key ca.key)"
