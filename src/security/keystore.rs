//! An SROS2 keystore, written as `ros2 security create_keystore / create_enclave /
//! create_permission` write it (sros2 `keystore/_keystore.py`, `_enclave.py`, `_permission.py`),
//! so keystores move between our node and rclcpp/rclpy nodes:
//!
//! ```text
//! KEYSTORE/public/ca.cert.pem            one P-256 CA, CN=sros2CA
//! KEYSTORE/public/{identity,permissions}_ca.cert.pem -> ca.cert.pem     (relative symlinks)
//! KEYSTORE/private/ca.key.pem            unencrypted PKCS#8
//! KEYSTORE/private/{identity,permissions}_ca.key.pem -> ca.key.pem
//! KEYSTORE/enclaves/governance.xml       SROS2's default governance, ROS_DOMAIN_ID
//! KEYSTORE/enclaves/governance.p7s       signed by the permissions CA
//! KEYSTORE/enclaves/<enclave>/{identity,permissions}_ca.cert.pem -> ../../public/…
//! KEYSTORE/enclaves/<enclave>/governance.p7s -> ../governance.p7s
//! KEYSTORE/enclaves/<enclave>/{cert.pem,key.pem}   CN=<enclave>, by the identity CA
//! KEYSTORE/enclaves/<enclave>/permissions.{xml,p7s} from a policy (default: allow all)
//! ```
//!
//! As SROS2: existing CA files, governance and enclave keys are kept (re-running is harmless);
//! permissions are rewritten.

use std::fs;
use std::path::{Path, PathBuf};

use openssl::pkey::{PKey, Private};
use openssl::x509::X509;

use super::pki::{self, ossl};
use super::policy::{self, PermissionsSpec};

/// SROS2's CA common name.
pub const CA_NAME: &str = "sros2CA";

/// SROS2's `policy/defaults/dds/governance.xml` for `domain_id`: unauthenticated participants
/// refused, join access control, discovery and liveliness ENCRYPT, RTPS SIGN, every topic with
/// read/write access control and metadata and data ENCRYPT (DDS Security §9.4.1.2).
pub fn governance_xml(domain_id: u16) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<dds xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd">
  <domain_access_rules>
    <domain_rule>
      <domains>
        <id>{domain_id}</id>
      </domains>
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
"#
    )
}

fn io(path: &Path) -> impl FnOnce(std::io::Error) -> String + '_ {
    move |e| format!("{}: {e}", path.display())
}

fn write(path: &Path, bytes: &[u8]) -> Result<(), String> {
    fs::write(path, bytes).map_err(io(path))
}

/// A relative symlink `dst -> src`, replaced if it points elsewhere (sros2 `create_symlink`).
fn symlink(src: &Path, dst: &Path) -> Result<(), String> {
    if fs::read_link(dst).is_ok_and(|cur| cur == src) {
        return Ok(());
    }
    if dst.symlink_metadata().is_ok() {
        fs::remove_file(dst).map_err(io(dst))?;
    }
    std::os::unix::fs::symlink(src, dst).map_err(io(dst))
}

fn load_cert(path: &Path) -> Result<X509, String> {
    let pem = fs::read(path).map_err(io(path))?;
    X509::from_pem(&pem).map_err(|e| format!("{}: {}", path.display(), ossl(e)))
}

fn load_key(path: &Path) -> Result<PKey<Private>, String> {
    let pem = fs::read(path).map_err(io(path))?;
    PKey::private_key_from_pem(&pem).map_err(|e| format!("{}: {}", path.display(), ossl(e)))
}

/// Whether `dir` holds a keystore (sros2 `is_valid_keystore`).
pub fn is_keystore(dir: &Path) -> bool {
    [
        "public/permissions_ca.cert.pem",
        "public/identity_ca.cert.pem",
        "private/permissions_ca.key.pem",
        "private/identity_ca.key.pem",
        "enclaves/governance.p7s",
    ]
    .iter()
    .all(|f| dir.join(f).is_file())
}

/// Creates a keystore at `dir` for `domain_id` (SROS2 reads it from `ROS_DOMAIN_ID`).
pub fn create_keystore(dir: &Path, domain_id: u16) -> Result<(), String> {
    if is_keystore(dir) {
        return Err(format!("{}: a keystore exists already", dir.display()));
    }
    for d in ["public", "private", "enclaves"] {
        fs::create_dir_all(dir.join(d)).map_err(io(&dir.join(d)))?;
    }
    let have_ca = [
        "public/permissions_ca.cert.pem",
        "private/permissions_ca.key.pem",
        "public/identity_ca.cert.pem",
        "private/identity_ca.key.pem",
    ]
    .iter()
    .all(|f| dir.join(f).is_file());
    if !have_ca {
        let key = pki::new_key()?;
        let cert = pki::certificate(
            &key,
            &pki::name(CA_NAME)?,
            None,
            pki::sros2_not_before(),
            pki::VALID_DAYS,
        )?;
        write(
            &dir.join("private/ca.key.pem"),
            &key.private_key_to_pem_pkcs8().map_err(ossl)?,
        )?;
        write(
            &dir.join("public/ca.cert.pem"),
            &cert.to_pem().map_err(ossl)?,
        )?;
        for which in ["permissions_ca", "identity_ca"] {
            symlink(
                Path::new("ca.cert.pem"),
                &dir.join(format!("public/{which}.cert.pem")),
            )?;
            symlink(
                Path::new("ca.key.pem"),
                &dir.join(format!("private/{which}.key.pem")),
            )?;
        }
    }
    let gov = dir.join("enclaves/governance.xml");
    if !gov.is_file() {
        write(&gov, governance_xml(domain_id).as_bytes())?;
    }
    let signed = dir.join("enclaves/governance.p7s");
    if !signed.is_file() {
        sign_file(dir, &gov, &signed)?;
    }
    Ok(())
}

/// Signs `file` into `out` with the keystore's permissions CA.
fn sign_file(keystore: &Path, file: &Path, out: &Path) -> Result<(), String> {
    let cert = load_cert(&keystore.join("public/permissions_ca.cert.pem"))?;
    let key = load_key(&keystore.join("private/permissions_ca.key.pem"))?;
    let content = fs::read(file).map_err(io(file))?;
    write(out, &pki::smime_sign(&cert, &key, &content)?)
}

/// `<keystore>/enclaves/<enclave>` for a valid enclave name (rcl's rule: an absolute
/// namespace-like name).
pub fn enclave_dir(keystore: &Path, enclave: &str) -> Result<PathBuf, String> {
    crate::params::names::validate_namespace(enclave)
        .map_err(|why| format!("enclave name {enclave:?} is invalid: {why}"))?;
    Ok(keystore
        .join("enclaves")
        .join(enclave.trim_start_matches('/')))
}

/// `../` repeated to climb from `enclaves/<enclave>` to the keystore root.
fn up_to_root(enclave: &str) -> PathBuf {
    let depth = 1 + enclave
        .trim_start_matches('/')
        .split('/')
        .filter(|s| !s.is_empty())
        .count();
    (0..depth).map(|_| "..").collect()
}

/// Creates enclave `enclave` in `keystore`: key and certificate (kept if present), the CA and
/// governance links, permissions from SROS2's default allow-all policy.
pub fn create_enclave(keystore: &Path, enclave: &str, domain_id: u16) -> Result<PathBuf, String> {
    if !is_keystore(keystore) {
        return Err(format!(
            "{}: not a keystore (create-keystore first)",
            keystore.display()
        ));
    }
    let dir = enclave_dir(keystore, enclave)?;
    fs::create_dir_all(&dir).map_err(io(&dir))?;
    let root = up_to_root(enclave);
    for c in ["identity_ca.cert.pem", "permissions_ca.cert.pem"] {
        symlink(&root.join("public").join(c), &dir.join(c))?;
    }
    // `enclaves/` is one level below the root: the governance link climbs one level less.
    let to_enclaves: PathBuf = root.iter().skip(1).collect();
    symlink(
        &to_enclaves.join("governance.p7s"),
        &dir.join("governance.p7s"),
    )?;
    let (cert_path, key_path) = (dir.join("cert.pem"), dir.join("key.pem"));
    if !cert_path.is_file() || !key_path.is_file() {
        let ca = load_cert(&keystore.join("public/identity_ca.cert.pem"))?;
        let ca_key = load_key(&keystore.join("private/identity_ca.key.pem"))?;
        let key = pki::new_key()?;
        let cert = pki::certificate(
            &key,
            &pki::name(enclave)?,
            Some((&ca, &ca_key)),
            pki::sros2_not_before(),
            pki::VALID_DAYS,
        )?;
        write(&key_path, &key.private_key_to_pem_pkcs8().map_err(ossl)?)?;
        write(&cert_path, &cert.to_pem().map_err(ossl)?)?;
    }
    write_permissions(
        keystore,
        enclave,
        &policy::default_policy(enclave),
        domain_id,
    )?;
    Ok(dir)
}

/// Writes and signs `permissions.xml` of `enclave` from the policy text (its `<enclave
/// path="…">` for this enclave), validity from the enclave's certificate.
pub fn write_permissions(
    keystore: &Path,
    enclave: &str,
    policy_xml: &str,
    domain_id: u16,
) -> Result<(), String> {
    let dir = enclave_dir(keystore, enclave)?;
    let cert = load_cert(&dir.join("cert.pem"))?;
    let spec = PermissionsSpec {
        domain_id,
        not_before: pki::iso(pki::to_utc(cert.not_before())?),
        not_after: pki::iso(pki::to_utc(cert.not_after())?),
    };
    let xml = policy::permissions_xml(policy_xml, enclave, &spec)?;
    let path = dir.join("permissions.xml");
    write(&path, xml.as_bytes())?;
    sign_file(keystore, &path, &dir.join("permissions.p7s"))
}

/// Creates permissions for an existing enclave from a policy file (`create-permission`).
pub fn create_permission(
    keystore: &Path,
    enclave: &str,
    policy_file: &Path,
    domain_id: u16,
) -> Result<(), String> {
    let text = fs::read_to_string(policy_file).map_err(io(policy_file))?;
    let dir = enclave_dir(keystore, enclave)?;
    if !dir.join("cert.pem").is_file() {
        return Err(format!(
            "{}: no such enclave (create-enclave first)",
            dir.display()
        ));
    }
    write_permissions(keystore, enclave, &text, domain_id)
        .map_err(|e| format!("{}: {e}", policy_file.display()))
}
