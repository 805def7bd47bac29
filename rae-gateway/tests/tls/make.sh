#!/bin/sh
# Makes the test certificates of tests/tls.rs (checked in, so the test needs no openssl):
# a certificate authority, the gateway's certificate for 127.0.0.1, a client certificate the
# authority signed, and a stranger's certificate signed by an authority of its own. Test keys
# only, valid 100 years: never use them for anything else.
set -eu
cd "$(dirname "$0")"
key() { openssl ecparam -name prime256v1 -genkey -noout | openssl pkcs8 -topk8 -nocrypt -out "$1"; }
ca() {
    key "$1-key.pem"
    openssl req -x509 -new -key "$1-key.pem" -out "$1.pem" -days 36500 -subj "/CN=$2" \
        -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign"
}
leaf() { # name, CN, signing CA, extensions
    key "$1-key.pem"
    openssl req -new -key "$1-key.pem" -subj "/CN=$2" -out "$1.csr"
    printf '%s\n' "basicConstraints=critical,CA:FALSE" "keyUsage=critical,digitalSignature" "$4" > "$1.ext"
    openssl x509 -req -in "$1.csr" -CA "$3.pem" -CAkey "$3-key.pem" -CAcreateserial \
        -out "$1.pem" -days 36500 -extfile "$1.ext"
    rm -f "$1.csr" "$1.ext"
}
ca ca "rae test authority"
ca stranger-ca "a stranger's authority"
leaf gateway "rae gateway" ca "subjectAltName=IP:127.0.0.1,DNS:localhost
extendedKeyUsage=serverAuth,clientAuth"
leaf manager "fleet manager" ca "subjectAltName=DNS:manager
extendedKeyUsage=clientAuth,serverAuth"
leaf stranger "stranger" stranger-ca "subjectAltName=DNS:stranger
extendedKeyUsage=clientAuth,serverAuth"
rm -f ./*.srl ca-key.pem stranger-ca-key.pem stranger-ca.pem
