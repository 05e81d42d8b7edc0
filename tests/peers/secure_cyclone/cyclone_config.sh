#!/usr/bin/env bash
# Prints a CYCLONEDDS_URI value for one enclave of a keystore (SROS2 file names), loopback only,
# with Cyclone's builtin security plugins. Optional: TRACE_FILE, a trace of TRACE_CATEGORY
# (e.g. discovery, which holds the handshake state machine) or, without it, of everything
# (verbosity finest).
#   cyclone_config.sh ENCLAVE_DIR [TRACE_FILE]
e=$1; trace=${2:-}
tr=""
if [ -n "$trace" ] && [ -n "${TRACE_CATEGORY:-}" ]; then
  tr="<Tracing><Category>$TRACE_CATEGORY</Category><OutputFile>$trace</OutputFile></Tracing>"
elif [ -n "$trace" ]; then
  tr="<Tracing><Verbosity>finest</Verbosity><OutputFile>$trace</OutputFile></Tracing>"
fi
cat <<XML
<CycloneDDS><Domain id="any">
<General><Interfaces><NetworkInterface name="lo" multicast="true"/></Interfaces></General>
$tr
<Security>
<Authentication>
<IdentityCertificate>file:$e/cert.pem</IdentityCertificate>
<IdentityCA>file:$e/identity_ca.cert.pem</IdentityCA>
<PrivateKey>file:$e/key.pem</PrivateKey>
</Authentication>
<AccessControl>
<Governance>file:$e/governance.p7s</Governance>
<PermissionsCA>file:$e/permissions_ca.cert.pem</PermissionsCA>
<Permissions>file:$e/permissions.p7s</Permissions>
</AccessControl>
</Security>
</Domain></CycloneDDS>
XML
