#!/usr/bin/env bash
# A throwaway PKI for DDS Security: a test CA, and per node an identity
# certificate and a signed permissions file that follow its role, plus the
# signed governance (authentication, access control and AES-GCM encryption
# on every topic of every domain). For tests and trials on one machine:
# never use the CA for real vehicles, and never commit what this writes.
# Usage: bash scripts/make_test_pki.sh OUT_DIR
# Writes OUT_DIR/ca.pem (and its key), governance.p7s, and for each node
# <node>.cert.pem, <node>.key.pem, <node>.permissions.p7s; and OUT_DIR/rogue/,
# the same for an outsider: a complete PKI of its own (another CA, its own
# governance, a "rogue" identity granted everything).
set -euo pipefail
out=${1:?usage: make_test_pki.sh OUT_DIR}
here=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
templates=$here/config/dds/security
mkdir -p "$out"
cd "$out"
days=36500  # a test CA's far expiry

key() { openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:prime256v1 -out "$1" 2>/dev/null; }
ca() {  # name, subject
  key "$1.key.pem"
  openssl req -x509 -new -key "$1.key.pem" -days "$days" -subj "$2" -out "$1.pem" \
    -addext "basicConstraints=critical,CA:true" \
    -addext "keyUsage=critical,digitalSignature,keyCertSign,cRLSign" 2>/dev/null
}
identity() {  # node, ca
  key "$1.key.pem"
  openssl req -new -key "$1.key.pem" -subj "/C=NO/O=Tandem/CN=$1" -out "$1.csr" 2>/dev/null
  openssl x509 -req -in "$1.csr" -CA "$2.pem" -CAkey "$2.key.pem" -CAcreateserial -days "$days" \
    -out "$1.cert.pem" 2>/dev/null
  rm -f "$1.csr"
}
sign() {  # in, out[, ca]
  local by=${3:-ca}
  openssl smime -sign -in "$1" -text -out "$2" -signer "$by.pem" -inkey "$by.key.pem" 2>/dev/null
}

ca ca "/C=NO/O=Tandem/CN=Tandem test CA"
ca rogue_ca "/C=NO/O=Elsewhere/CN=Another CA"
sign "$templates/governance.xml" governance.p7s

# Roles: what each node may publish and subscribe (topics.hpp).
status=tandem/status
declare -A publish subscribe
publish[uav_node]="tandem/uav/obstacles tandem/uav/setpoint $status"
subscribe[uav_node]="tandem/usv/state tandem/uav/state tandem/uav/camera tandem/usv/plan tandem/clock $status"
publish[usv_node]="tandem/usv/plan tandem/usv/thrust tandem/usv/tracks $status"
subscribe[usv_node]="tandem/usv/state tandem/uav/obstacles tandem/usv/scan tandem/usv/goal tandem/clock $status"
# The vessel side: the simulator (the world, the vessel and the UAV's sensors; the operator's goal) ...
publish[sim_node]="tandem/usv/state tandem/sim/usv_state_true tandem/sim/tracks_true tandem/uav/state tandem/uav/camera tandem/usv/scan tandem/clock tandem/usv/goal $status"
# (it reads the goal topic to withdraw its scenario goal once another writer's is newer)
subscribe[sim_node]="tandem/usv/thrust tandem/uav/setpoint tandem/usv/goal $status"
# ... or the real vessel's bridge: its state only.
publish[otter_bridge]="tandem/usv/state $status"
subscribe[otter_bridge]="tandem/usv/thrust $status"

topics_xml() { for t in $1; do printf '            <topic>%s</topic>\n' "$t"; done; }
for node in uav_node usv_node sim_node otter_bridge; do
  identity "$node" ca
  cat > "$node.permissions.xml" <<XML
<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
     xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-Security/20170801/omg_shared_ca_permissions.xsd">
  <permissions>
    <grant name="$node">
      <subject_name>CN=$node,O=Tandem,C=NO</subject_name>
      <validity>
        <not_before>2020-01-01T00:00:00</not_before>
        <not_after>2100-01-01T00:00:00</not_after>
      </validity>
      <allow_rule>
        <domains><id_range><min>0</min><max>232</max></id_range></domains>
        <publish>
          <topics>
$(topics_xml "${publish[$node]}")
          </topics>
        </publish>
        <subscribe>
          <topics>
$(topics_xml "${subscribe[$node]}")
          </topics>
        </subscribe>
      </allow_rule>
      <default>DENY</default>
    </grant>
  </permissions>
</dds>
XML
  sign "$node.permissions.xml" "$node.permissions.p7s"
done
# An outsider: well-formed, from a CA Tandem does not trust, granted
# everything by its own permissions.
identity rogue rogue_ca
sed -e 's|CN=uav_node|CN=rogue|; s|<grant name="uav_node">|<grant name="rogue">|' \
    -e 's|<topic>[^<]*</topic>|<topic>*</topic>|' uav_node.permissions.xml > rogue.permissions.xml
sign rogue.permissions.xml rogue.permissions.p7s rogue_ca
mkdir -p rogue
sign "$templates/governance.xml" rogue/governance.p7s rogue_ca
cp rogue_ca.pem rogue/ca.pem
mv rogue.cert.pem rogue.key.pem rogue.permissions.p7s rogue/
rm -f ./*.srl rogue.permissions.xml
echo "test PKI in $out: CA, governance, and identity + permissions for uav_node usv_node sim_node otter_bridge (and a rogue)"
