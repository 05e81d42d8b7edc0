#!/usr/bin/env bash
# Writes a keystore in SROS2's layout and formats with the openssl CLI only (no ROS needed):
# one P-256 CA used as identity and permissions CA, unencrypted PKCS#8 keys, S/MIME (text,
# detached, SHA-256) signed governance and permissions, SROS2's default governance
# (discovery and liveliness ENCRYPT, RTPS SIGN, every topic ENCRYPT with access control).
#
#   make_keystore.sh DIR CA_NAME ENCLAVE:ALLOW_PUBLISH:ALLOW_SUBSCRIBE ...
# (Domain ids 0..230: Cyclone rejects a governance range beyond 230, the largest valid id.)
# ALLOW_* are comma-separated DDS topic names (rt/cmd_vel, ...) or '*'; an empty list grants
# nothing. Each enclave ends in DIR/enclaves/ENCLAVE with SROS2's six file names.
set -eu
dir=$1; ca=$2; shift 2
mkdir -p "$dir/public" "$dir/private" "$dir/enclaves"
if [ ! -f "$dir/private/ca.key.pem" ]; then
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$dir/private/ca.key.pem" 2>/dev/null
  openssl req -new -x509 -sha256 -days 30 -key "$dir/private/ca.key.pem" -subj "/CN=$ca" \
    -addext "basicConstraints=critical,CA:TRUE" -out "$dir/public/ca.cert.pem"
fi
cakey=$dir/private/ca.key.pem; cacert=$dir/public/ca.cert.pem
sign() { openssl smime -sign -text -md sha256 -in "$1" -signer "$cacert" -inkey "$cakey" -out "$2"; }
cat > "$dir/governance.xml" <<'GOV'
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains><id_range><min>0</min><max>230</max></id_range></domains>
      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>
      <enable_join_access_control>true</enable_join_access_control>
      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>
      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>
      <rtps_protection_kind>SIGN</rtps_protection_kind>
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
GOV
[ -n "${QG_GOVERNANCE_XML:-}" ] && cp "$QG_GOVERNANCE_XML" "$dir/governance.xml"
sign "$dir/governance.xml" "$dir/governance.p7s"
topics() { # comma list -> <topic> elements
  local IFS=,; set -f; for t in $1; do printf "<topic>%s</topic>" "$t"; done; set +f; }
for spec in "$@"; do
  IFS=: read -r name pubs subs <<<"$spec"
  e=$dir/enclaves/$name; mkdir -p "$e"
  openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$e/key.pem" 2>/dev/null
  openssl req -new -key "$e/key.pem" -subj "/CN=$name" -out "$e/req.pem"
  openssl x509 -req -sha256 -days 30 -in "$e/req.pem" -CA "$cacert" -CAkey "$cakey" \
    -CAcreateserial -out "$e/cert.pem" 2>/dev/null
  rm -f "$e/req.pem"
  cp "$cacert" "$e/identity_ca.cert.pem"; cp "$cacert" "$e/permissions_ca.cert.pem"
  cp "$dir/governance.p7s" "$e/governance.p7s"
  nb=$(date -u -d '-1 day' +%Y-%m-%dT%H:%M:%S); na=$(date -u -d '+30 days' +%Y-%m-%dT%H:%M:%S)
  pubxml=""; subxml=""
  [ -n "$pubs" ] && pubxml="<publish><topics>$(topics "$pubs")</topics></publish>"
  [ -n "$subs" ] && subxml="<subscribe><topics>$(topics "$subs")</topics></subscribe>"
  cat > "$e/permissions.xml" <<PERM
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$name">
      <subject_name>CN=$name</subject_name>
      <validity><not_before>$nb</not_before><not_after>$na</not_after></validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>230</max></id_range></domains>
        $pubxml
        $subxml
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
PERM
  sign "$e/permissions.xml" "$e/permissions.p7s"
done
