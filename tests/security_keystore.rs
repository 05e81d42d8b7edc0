//! SROS2 keystores without DDS: the `quartic_gait security` subcommands write SROS2's layout,
//! and `openssl verify` / `openssl smime -verify` accept what they wrote; the node refuses each
//! bad enclave under `ROS_SECURITY_STRATEGY=Enforce` with exit status 2 and a message naming
//! the file and the reason, before it creates any DDS entity.
#![cfg(feature = "security")]

#[path = "common/secure.rs"]
mod secure;

use std::fs;
use std::path::Path;
use std::process::Command;
use std::time::Duration;

use quartic_gait::security::{pki, policy};
use secure::*;

fn openssl(args: &[&str]) -> (bool, String) {
    let out = Command::new("openssl")
        .args(args)
        .output()
        .expect("openssl CLI");
    (
        out.status.success(),
        format!(
            "{}{}",
            String::from_utf8_lossy(&out.stdout),
            String::from_utf8_lossy(&out.stderr)
        ),
    )
}

#[test]
fn the_keystore_has_sros2s_layout_and_verifies_with_openssl() {
    let dir = scratch("layout");
    let ks = dir.join("ks");
    keystore(&ks, 5, &["/quartic_gait_node", "/robot/commander"]);
    let link = |p: &str| fs::read_link(ks.join(p)).unwrap().display().to_string();
    assert_eq!(link("public/identity_ca.cert.pem"), "ca.cert.pem");
    assert_eq!(link("public/permissions_ca.cert.pem"), "ca.cert.pem");
    assert_eq!(link("private/identity_ca.key.pem"), "ca.key.pem");
    assert_eq!(link("private/permissions_ca.key.pem"), "ca.key.pem");
    assert_eq!(
        link("enclaves/quartic_gait_node/identity_ca.cert.pem"),
        "../../public/identity_ca.cert.pem"
    );
    assert_eq!(
        link("enclaves/robot/commander/permissions_ca.cert.pem"),
        "../../../public/permissions_ca.cert.pem"
    );
    assert_eq!(
        link("enclaves/robot/commander/governance.p7s"),
        "../../governance.p7s"
    );
    let ca = ks.join("public/ca.cert.pem");
    let ca = ca.to_str().unwrap();
    let (_, subject) = openssl(&[
        "x509",
        "-in",
        ca,
        "-noout",
        "-subject",
        "-ext",
        "basicConstraints",
    ]);
    assert!(subject.contains("CN = sros2CA"), "{subject}");
    assert!(
        subject.contains("critical") && subject.contains("CA:TRUE, pathlen:1"),
        "{subject}"
    );
    let key = fs::read_to_string(ks.join("private/ca.key.pem")).unwrap();
    assert!(
        key.starts_with("-----BEGIN PRIVATE KEY-----"),
        "unencrypted PKCS#8"
    );
    let (_, text) = openssl(&[
        "pkey",
        "-in",
        ks.join("private/ca.key.pem").to_str().unwrap(),
        "-noout",
        "-text",
    ]);
    assert!(
        text.contains("prime256v1") || text.contains("P-256"),
        "{text}"
    );

    for e in ["quartic_gait_node", "robot/commander"] {
        let d = ks.join("enclaves").join(e);
        let p = |f: &str| d.join(f).to_str().unwrap().to_string();
        let (ok, out) = openssl(&["verify", "-CAfile", ca, &p("cert.pem")]);
        assert!(ok, "openssl verify {e}: {out}");
        let (_, subj) = openssl(&[
            "x509",
            "-in",
            &p("cert.pem"),
            "-noout",
            "-subject",
            "-dates",
        ]);
        assert!(subj.contains(&format!("CN = /{e}")), "{subj}");
        for (f, what) in [
            ("governance.p7s", "<domain_access_rules>"),
            ("permissions.p7s", "<grant name="),
        ] {
            let (ok, out) = openssl(&["smime", "-verify", "-in", &p(f), "-CAfile", ca, "-text"]);
            assert!(
                ok && out.contains("Verification successful"),
                "{e}/{f}: {out}"
            );
            assert!(out.contains(what), "{e}/{f}: {out}");
            let smime = fs::read_to_string(d.join(f)).unwrap();
            assert!(
                smime.contains("micalg=\"sha-256\""),
                "{f}: SHA-256 signature"
            );
            assert!(
                smime.contains("multipart/signed"),
                "{f}: detached, clear-signed"
            );
        }
        let perms = fs::read_to_string(d.join("permissions.xml")).unwrap();
        assert!(
            perms.contains(&format!("<subject_name>CN=/{e}</subject_name>")),
            "{perms}"
        );
        assert!(perms.contains("<id>5</id>"), "domain from ROS_DOMAIN_ID");
    }
    // The node's own permissions, from params/quartic_gait_policy.xml.
    let perms = fs::read_to_string(ks.join("enclaves/quartic_gait_node/permissions.xml")).unwrap();
    for t in [
        "rt/leg_force",
        "rt/cmd_vel",
        "rq/quartic_gait_node/set_parametersRequest",
        "rr/quartic_gait_node/set_parametersReply",
        "ros_discovery_info",
        "rt/rosout",
    ] {
        assert!(
            perms.contains(&format!("<topic>{t}</topic>")),
            "{t}: {perms}"
        );
    }
    let gov = fs::read_to_string(ks.join("enclaves/governance.xml")).unwrap();
    assert!(gov.contains("<discovery_protection_kind>ENCRYPT</discovery_protection_kind>"));
    assert!(gov.contains("<rtps_protection_kind>SIGN</rtps_protection_kind>"));
    assert!(gov.contains("<data_protection_kind>ENCRYPT</data_protection_kind>"));
    let _ = fs::remove_dir_all(dir);
}

/// Runs the node with Enforce on `keystore` and `args`; (exit code, stderr).
fn enforce(keystore: &Path, args: &[&str], log: &Path) -> (Option<i32>, String) {
    let mut c = node_command(9, args, log);
    c.env("ROS_SECURITY_ENABLE", "true")
        .env("ROS_SECURITY_STRATEGY", "Enforce")
        .env("ROS_SECURITY_KEYSTORE", keystore);
    let mut child = c.spawn().unwrap();
    let code = wait_exit(&mut child, Duration::from_secs(60));
    (code, read(log))
}

/// Re-signs `xml` with the keystore's permissions CA into `out` (a permissions file that is
/// validly signed but wrong in content).
fn sign_into(ks: &Path, xml: &str, out: &Path) {
    let ca =
        openssl::x509::X509::from_pem(&fs::read(ks.join("public/ca.cert.pem")).unwrap()).unwrap();
    let key = openssl::pkey::PKey::private_key_from_pem(
        &fs::read(ks.join("private/ca.key.pem")).unwrap(),
    )
    .unwrap();
    fs::write(out, pki::smime_sign(&ca, &key, xml.as_bytes()).unwrap()).unwrap();
}

/// A certificate for the enclave `/quartic_gait_node`, signed by the keystore's CA, valid from
/// `from` (Unix s) for `days`, with its key, into the enclave directory.
fn reissue(ks: &Path, from: i64, days: i64) {
    let ca =
        openssl::x509::X509::from_pem(&fs::read(ks.join("public/ca.cert.pem")).unwrap()).unwrap();
    let ca_key = openssl::pkey::PKey::private_key_from_pem(
        &fs::read(ks.join("private/ca.key.pem")).unwrap(),
    )
    .unwrap();
    let key = pki::new_key().unwrap();
    let cert = pki::certificate(
        &key,
        &pki::name("/quartic_gait_node").unwrap(),
        Some((&ca, &ca_key)),
        from,
        days,
    )
    .unwrap();
    let d = ks.join("enclaves/quartic_gait_node");
    fs::write(d.join("key.pem"), key.private_key_to_pem_pkcs8().unwrap()).unwrap();
    fs::write(d.join("cert.pem"), cert.to_pem().unwrap()).unwrap();
}

#[test]
fn enforce_refuses_each_bad_enclave_with_status_2_and_the_file() {
    let dir = scratch("bad");
    let good = dir.join("good");
    keystore(&good, 9, &["/quartic_gait_node", "/quartic_gait_commander"]);
    let other = dir.join("other");
    keystore(&other, 9, &["/quartic_gait_node"]);
    let now = chrono::Utc::now().timestamp();
    const NODE_DIR: &str = "enclaves/quartic_gait_node";

    // Each case: a fresh copy of the good keystore, one fault, the file and words expected.
    type Break = Box<dyn Fn(&Path)>;
    let cases: Vec<(&str, Break, &str, &str)> = vec![
        (
            "missing file",
            Box::new(|ks| {
                fs::remove_file(ks.join("enclaves/quartic_gait_node/permissions.p7s")).unwrap()
            }),
            "permissions.p7s",
            "missing",
        ),
        (
            "expired certificate",
            Box::new(move |ks| reissue(ks, now - 20 * 86_400, 10)),
            "cert.pem",
            "expired",
        ),
        (
            "certificate not yet valid",
            Box::new(move |ks| reissue(ks, now + 10 * 86_400, 10)),
            "cert.pem",
            "not yet valid",
        ),
        (
            "certificate of another CA",
            Box::new({
                let other = other.clone();
                move |ks: &Path| {
                    for f in ["cert.pem", "key.pem"] {
                        fs::copy(other.join(NODE_DIR).join(f), ks.join(NODE_DIR).join(f)).unwrap();
                    }
                }
            }),
            "cert.pem",
            "not signed by the identity CA",
        ),
        (
            "governance signed by another CA",
            Box::new({
                let other = other.clone();
                move |ks: &Path| {
                    fs::remove_file(ks.join("enclaves/governance.p7s")).unwrap();
                    fs::copy(
                        other.join("enclaves/governance.p7s"),
                        ks.join("enclaves/governance.p7s"),
                    )
                    .unwrap();
                }
            }),
            "governance.p7s",
            "S/MIME signature invalid",
        ),
        (
            "permissions tampered",
            Box::new(|ks| {
                let p = ks.join("enclaves/quartic_gait_node/permissions.p7s");
                let s = fs::read_to_string(&p).unwrap().replacen(
                    "<default>DENY</default>",
                    "<default>ALLOW</default>",
                    1,
                );
                fs::write(p, s).unwrap();
            }),
            "permissions.p7s",
            "S/MIME signature invalid",
        ),
        (
            "permissions without the node's cmd_vel",
            Box::new(|ks| {
                let policy = fs::read_to_string(secure::policy()).unwrap().replacen(
                    "<topic>cmd_vel</topic>",
                    "",
                    1,
                );
                let f = ks.join("no_cmd_vel.xml");
                fs::write(&f, policy).unwrap();
                security_cli(
                    &[
                        "create-permission",
                        ks.to_str().unwrap(),
                        "/quartic_gait_node",
                        f.to_str().unwrap(),
                    ],
                    9,
                );
            }),
            "permissions.p7s",
            "subscribe rt/cmd_vel",
        ),
        (
            "permissions of another subject",
            Box::new(|ks| {
                for f in ["permissions.xml", "permissions.p7s"] {
                    fs::copy(
                        ks.join("enclaves/quartic_gait_commander").join(f),
                        ks.join(NODE_DIR).join(f),
                    )
                    .unwrap();
                }
            }),
            "permissions.p7s",
            "no grant for the subject of cert.pem (CN=/quartic_gait_node)",
        ),
        (
            "permissions expired",
            Box::new(|ks| {
                let spec = policy::PermissionsSpec {
                    domain_id: 9,
                    not_before: "2020-01-01T00:00:00".into(),
                    not_after: "2021-01-01T00:00:00".into(),
                };
                let xml = policy::permissions_xml(
                    &fs::read_to_string(secure::policy()).unwrap(),
                    "/quartic_gait_node",
                    &spec,
                )
                .unwrap();
                sign_into(ks, &xml, &ks.join(NODE_DIR).join("permissions.p7s"));
            }),
            "permissions.p7s",
            "is valid from 2020-01-01 00:00:00 UTC to 2021-01-01",
        ),
        (
            "permissions of another domain",
            Box::new(|ks| {
                let p = secure::policy();
                security_cli(
                    &[
                        "create-permission",
                        ks.to_str().unwrap(),
                        "/quartic_gait_node",
                        p.to_str().unwrap(),
                        "--domain-id",
                        "3",
                    ],
                    9,
                );
            }),
            "permissions.p7s",
            "does not allow what the node does itself on domain 9",
        ),
        (
            "encrypted key",
            Box::new(|ks| {
                let k = ks.join(NODE_DIR).join("key.pem");
                let enc = ks.join("enc.pem");
                let (ok, out) = openssl(&[
                    "pkcs8",
                    "-topk8",
                    "-in",
                    k.to_str().unwrap(),
                    "-out",
                    enc.to_str().unwrap(),
                    "-v2",
                    "aes256",
                    "-passout",
                    "pass:secret",
                ]);
                assert!(ok, "{out}");
                fs::rename(enc, k).unwrap();
            }),
            "key.pem",
            "encrypted private key",
        ),
        (
            "key of another certificate",
            Box::new({
                let other = other.clone();
                move |ks: &Path| {
                    fs::copy(
                        other.join(NODE_DIR).join("key.pem"),
                        ks.join(NODE_DIR).join("key.pem"),
                    )
                    .unwrap();
                }
            }),
            "key.pem",
            "is not the key of cert.pem",
        ),
    ];
    let mut failures = Vec::new();
    for (i, (what, breaks, file, reason)) in cases.iter().enumerate() {
        let ks = dir.join(format!("case{i}"));
        let copied = Command::new("cp")
            .args(["-a", good.to_str().unwrap(), ks.to_str().unwrap()])
            .status()
            .unwrap();
        assert!(copied.success());
        breaks(&ks);
        let (code, err) = enforce(&ks, &[], &dir.join(format!("case{i}.log")));
        let named = err.contains(&format!("{file}: ")) && err.contains(reason);
        eprintln!(
            "{what}: exit {code:?}: {}",
            err.lines().last().unwrap_or("")
        );
        if code != Some(2) || !named || err.lines().filter(|l| l.contains("error")).count() != 1 {
            failures.push(format!(
                "{what}: exit {code:?}, expected 2 and `{file}: …{reason}`: {err}"
            ));
        }
    }
    // No keystore variable, and an enclave that does not exist.
    let (code, err) = enforce(Path::new(""), &[], &dir.join("nokeystore.log"));
    if code != Some(2) || !err.contains("ROS_SECURITY_KEYSTORE is not set") {
        failures.push(format!("no keystore: {code:?} {err}"));
    }
    let (code, err) = enforce(
        &good,
        &["--ros-args", "--enclave", "/nobody"],
        &dir.join("noenclave.log"),
    );
    if code != Some(2) || !err.contains("enclaves/nobody: enclave directory missing") {
        failures.push(format!("missing enclave: {code:?} {err}"));
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
    let _ = fs::remove_dir_all(dir);
}
