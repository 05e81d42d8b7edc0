//! Checks an enclave directory before RustDDS gets it, so that a bad keystore is refused with
//! the file and the reason (RustDDS reports most faults as one vague "security plugin" error, or
//! not at all until a peer fails to match). What is checked is what DDS Security's builtin
//! plugins check (DDS Security 1.1 §9.3 authentication, §9.4 access control), plus RustDDS's
//! own limits (unencrypted PKCS#8 keys; governance and permissions signed with ECDSA):
//!
//! - the six files of the enclave exist;
//! - the identity CA, permissions CA and identity certificates parse, and are valid now;
//! - `cert.pem` chains to `identity_ca.cert.pem`; `key.pem` is its key;
//! - `governance.p7s` and `permissions.p7s` are S/MIME signed by the permissions CA;
//! - the governance has a rule for the domain;
//! - the permissions have a grant for the certificate's subject, valid now, which allows every
//!   publish and subscribe the node will do itself (RustDDS checks local permissions when a
//!   writer or reader is created).

use std::fs;
use std::path::{Path, PathBuf};

use chrono::{DateTime, Utc};
use openssl::pkcs7::{Pkcs7, Pkcs7Flags};
use openssl::pkey::{Id, PKey};
use openssl::stack::Stack;
use openssl::x509::store::X509StoreBuilder;
use openssl::x509::{X509, X509StoreContext};

use super::permissions::{Action, Permissions, subject_pairs};
use super::pki::{self, ossl};
use super::xml::Element;

/// The files RustDDS reads from an enclave (`with_ros_default_names`, rmw_dds_common's names).
pub const ENCLAVE_FILES: [&str; 6] = [
    "identity_ca.cert.pem",
    "cert.pem",
    "key.pem",
    "permissions_ca.cert.pem",
    "governance.p7s",
    "permissions.p7s",
];

/// Why an enclave is refused: the file and the reason.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{}: {reason}", file.display())]
pub struct EnclaveFault {
    /// The file at fault.
    pub file: PathBuf,
    /// What is wrong with it.
    pub reason: String,
}

/// What the node will publish and subscribe itself, by DDS topic name (`rt/leg_force`, …).
#[derive(Debug, Clone, Default)]
pub struct Needs {
    /// DDS domain.
    pub domain_id: u16,
    /// (publish or subscribe, DDS topic name).
    pub topics: Vec<(Action, String)>,
}

/// What a valid enclave is.
#[derive(Debug, Clone)]
pub struct EnclaveInfo {
    /// The enclave directory.
    pub dir: PathBuf,
    /// Subject of `cert.pem`.
    pub subject: String,
    /// Its expiry.
    pub not_after: DateTime<Utc>,
}

struct Ctx<'a> {
    dir: &'a Path,
}

impl Ctx<'_> {
    fn path(&self, f: &str) -> PathBuf {
        self.dir.join(f)
    }

    fn fault(&self, f: &str, reason: impl Into<String>) -> EnclaveFault {
        EnclaveFault {
            file: self.path(f),
            reason: reason.into(),
        }
    }

    fn read(&self, f: &str) -> Result<Vec<u8>, EnclaveFault> {
        fs::read(self.path(f)).map_err(|e| match e.kind() {
            std::io::ErrorKind::NotFound => self.fault(f, "missing"),
            _ => self.fault(f, format!("unreadable: {e}")),
        })
    }

    fn cert(&self, f: &str, now: DateTime<Utc>) -> Result<X509, EnclaveFault> {
        let pem = self.read(f)?;
        let cert = X509::from_pem(&pem)
            .map_err(|e| self.fault(f, format!("not a PEM X.509 certificate ({})", ossl(e))))?;
        let date = |t| pki::to_utc(t).map_err(|e| self.fault(f, e));
        let (from, to) = (date(cert.not_before())?, date(cert.not_after())?);
        if now < from {
            return Err(self.fault(
                f,
                format!("certificate not yet valid: valid from {from} (now {now})"),
            ));
        }
        if now > to {
            return Err(self.fault(f, format!("certificate expired on {to} (now {now})")));
        }
        Ok(cert)
    }

    /// Verifies an S/MIME file against the permissions CA and returns its content.
    fn signed(&self, f: &str, ca: &X509) -> Result<Vec<u8>, EnclaveFault> {
        let smime = self.read(f)?;
        let (p7, content) = Pkcs7::from_smime(&smime)
            .map_err(|e| self.fault(f, format!("not S/MIME ({})", ossl(e))))?;
        let content = content
            .ok_or_else(|| self.fault(f, "not a detached (clear-signed) S/MIME document"))?;
        let mut store = X509StoreBuilder::new().map_err(|e| self.fault(f, ossl(e)))?;
        store
            .add_cert(ca.clone())
            .map_err(|e| self.fault(f, ossl(e)))?;
        let store = store.build();
        let certs = Stack::new().map_err(|e| self.fault(f, ossl(e)))?;
        let mut out = Vec::new();
        p7.verify(
            &certs,
            &store,
            Some(&content),
            Some(&mut out),
            Pkcs7Flags::TEXT,
        )
        .map_err(|e| {
            self.fault(
                f,
                format!(
                    "S/MIME signature invalid or not by the permissions CA {} ({})",
                    pki::subject_string(ca),
                    ossl(e)
                ),
            )
        })?;
        Ok(out)
    }
}

/// Checks the enclave `dir` for a node that needs `needs`, at time `now`.
pub fn check_enclave(
    dir: &Path,
    needs: &Needs,
    now: DateTime<Utc>,
) -> Result<EnclaveInfo, EnclaveFault> {
    let c = Ctx { dir };
    if !dir.is_dir() {
        return Err(EnclaveFault {
            file: dir.to_path_buf(),
            reason: "enclave directory missing".into(),
        });
    }
    for f in ENCLAVE_FILES {
        c.read(f)?;
    }
    let identity_ca = c.cert("identity_ca.cert.pem", now)?;
    let cert = c.cert("cert.pem", now)?;
    // The chain: cert.pem issued and signed by the identity CA (the CA itself is trusted).
    let verified = (|| {
        let mut store = X509StoreBuilder::new()?;
        store.add_cert(identity_ca.clone())?;
        let store = store.build();
        let chain = Stack::new()?;
        let mut ctx = X509StoreContext::new()?;
        ctx.init(&store, &cert, &chain, |x| {
            Ok(x.verify_cert()?.then_some(()).ok_or_else(|| x.error()))
        })
    })();
    match verified {
        Ok(Ok(())) => {}
        Ok(Err(why)) => {
            return Err(c.fault(
                "cert.pem",
                format!(
                    "not signed by the identity CA {} ({})",
                    pki::subject_string(&identity_ca),
                    why.error_string()
                ),
            ));
        }
        Err(e) => return Err(c.fault("cert.pem", ossl(e))),
    }
    let key_pem = c.read("key.pem")?;
    let key_text = String::from_utf8_lossy(&key_pem);
    if key_text.contains("ENCRYPTED") {
        return Err(c.fault(
            "key.pem",
            "encrypted private key: RustDDS reads only unencrypted PKCS#8 keys",
        ));
    }
    if !key_text.contains("-----BEGIN PRIVATE KEY-----") {
        return Err(c.fault(
            "key.pem",
            "not an unencrypted PKCS#8 PEM key (BEGIN PRIVATE KEY), which RustDDS requires",
        ));
    }
    let key = PKey::private_key_from_pem(&key_pem)
        .map_err(|e| c.fault("key.pem", format!("unreadable key ({})", ossl(e))))?;
    let public = cert
        .public_key()
        .map_err(|e| c.fault("cert.pem", ossl(e)))?;
    if !key.public_eq(&public) {
        return Err(c.fault("key.pem", "is not the key of cert.pem"));
    }
    let permissions_ca = c.cert("permissions_ca.cert.pem", now)?;
    let ca_key = permissions_ca
        .public_key()
        .map_err(|e| c.fault("permissions_ca.cert.pem", ossl(e)))?;
    if ca_key.id() != Id::EC {
        return Err(c.fault(
            "permissions_ca.cert.pem",
            "not an EC key: RustDDS accepts only ECDSA-SHA256-signed governance and permissions",
        ));
    }
    let gov = c.signed("governance.p7s", &permissions_ca)?;
    let gov = String::from_utf8_lossy(&gov);
    let gov = Element::parse(&gov).map_err(|e| c.fault("governance.p7s", e))?;
    let domain_listed = gov
        .first("domain_access_rules")
        .into_iter()
        .flat_map(|r| r.all("domain_rule"))
        .flat_map(|r| r.all("domains"))
        .any(|d| governs(d, needs.domain_id));
    if !domain_listed {
        return Err(c.fault(
            "governance.p7s",
            format!("no domain_rule for domain {}", needs.domain_id),
        ));
    }
    let perms = c.signed("permissions.p7s", &permissions_ca)?;
    let perms = Permissions::parse(&String::from_utf8_lossy(&perms))
        .map_err(|e| c.fault("permissions.p7s", e))?;
    let subject = pki::subject_string(&cert);
    let mine = subject_pairs(&subject);
    let for_me: Vec<_> = perms
        .grants
        .iter()
        .filter(|g| subject_pairs(&g.subject_name) == mine)
        .collect();
    if for_me.is_empty() {
        let names: Vec<_> = perms
            .grants
            .iter()
            .map(|g| g.subject_name.as_str())
            .collect();
        return Err(c.fault(
            "permissions.p7s",
            format!(
                "no grant for the subject of cert.pem ({subject}); grants are for: {}",
                names.join("; ")
            ),
        ));
    }
    let grant = for_me.iter().find(|g| g.valid_at(now)).ok_or_else(|| {
        let g = for_me[0];
        c.fault(
            "permissions.p7s",
            format!(
                "the grant for {subject} is valid from {} to {} (now {now})",
                g.not_before, g.not_after
            ),
        )
    })?;
    let missing: Vec<String> = needs
        .topics
        .iter()
        .filter(|(a, t)| !grant.allows(*a, needs.domain_id, t))
        .map(|(a, t)| format!("{} {t}", a.as_str()))
        .collect();
    if !missing.is_empty() {
        return Err(c.fault(
            "permissions.p7s",
            format!(
                "the grant for {subject} does not allow what the node does itself on domain {}: {}",
                needs.domain_id,
                missing.join(", ")
            ),
        ));
    }
    let not_after = pki::to_utc(cert.not_after()).map_err(|e| c.fault("cert.pem", e))?;
    Ok(EnclaveInfo {
        dir: dir.to_path_buf(),
        subject,
        not_after,
    })
}

fn governs(domains: &Element, d: u16) -> bool {
    domains.children.iter().any(|c| match c.name.as_str() {
        "id" => c.text.parse::<u16>() == Ok(d),
        "id_range" => {
            let n = |t: &str, def: u16| {
                c.first(t)
                    .map_or(Some(def), |e| e.text.parse::<u16>().ok())
            };
            matches!((n("min", 0), n("max", u16::MAX)), (Some(lo), Some(hi)) if (lo..=hi).contains(&d))
        }
        _ => false,
    })
}
