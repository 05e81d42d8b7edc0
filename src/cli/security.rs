//! `quartic_gait security …`: an SROS2 keystore without a ROS installation (feature
//! `security`), in `ros2 security`'s layout and formats ([`crate::security::keystore`]).

use std::io::Write;
use std::path::PathBuf;

use clap::{Args, Subcommand};

use crate::security::keystore;

/// `security` arguments.
#[derive(Args, Debug)]
pub struct SecurityArgs {
    /// What to create.
    #[command(subcommand)]
    pub command: SecurityCommand,
}

/// `security` subcommands (`ros2 security create_keystore / create_enclave /
/// create_permission`).
#[derive(Subcommand, Debug)]
pub enum SecurityCommand {
    /// A keystore: one P-256 CA (identity and permissions) and the signed default governance.
    CreateKeystore {
        /// Keystore directory (created).
        dir: PathBuf,
        /// Domain id of the governance (default: ROS_DOMAIN_ID, else 0, as sros2).
        #[arg(long)]
        domain_id: Option<u16>,
    },
    /// An enclave: key, certificate `CN=NAME`, and allow-all permissions (SROS2's default).
    CreateEnclave {
        /// Keystore directory.
        dir: PathBuf,
        /// Enclave name, e.g. /quartic_gait_node.
        name: String,
        /// Domain id of the permissions (default: ROS_DOMAIN_ID, else 0).
        #[arg(long)]
        domain_id: Option<u16>,
    },
    /// Permissions of an enclave from an SROS2 policy file (its `<enclave path="NAME">`).
    CreatePermission {
        /// Keystore directory.
        dir: PathBuf,
        /// Enclave name.
        name: String,
        /// SROS2 policy XML (e.g. params/quartic_gait_policy.xml).
        policy: PathBuf,
        /// Domain id of the permissions (default: ROS_DOMAIN_ID, else 0).
        #[arg(long)]
        domain_id: Option<u16>,
    },
}

/// sros2's `domain_id()`: `ROS_DOMAIN_ID` or 0.
fn domain(given: Option<u16>) -> Result<u16, String> {
    match given {
        Some(d) => Ok(d),
        None => match std::env::var("ROS_DOMAIN_ID") {
            Ok(s) if !s.trim().is_empty() => s
                .trim()
                .parse()
                .map_err(|_| format!("ROS_DOMAIN_ID={s:?} is not a domain id")),
            _ => Ok(0),
        },
    }
}

/// Runs a `security` subcommand.
pub fn run(a: SecurityArgs, out: &mut dyn Write) -> Result<(), Box<dyn std::error::Error>> {
    match a.command {
        SecurityCommand::CreateKeystore { dir, domain_id } => {
            keystore::create_keystore(&dir, domain(domain_id)?)?;
            writeln!(out, "created keystore {}", dir.display())?;
        }
        SecurityCommand::CreateEnclave {
            dir,
            name,
            domain_id,
        } => {
            let path = keystore::create_enclave(&dir, &name, domain(domain_id)?)?;
            writeln!(out, "created enclave {name} in {}", path.display())?;
        }
        SecurityCommand::CreatePermission {
            dir,
            name,
            policy,
            domain_id,
        } => {
            keystore::create_permission(&dir, &name, &policy, domain(domain_id)?)?;
            writeln!(
                out,
                "created permissions of {name} from {}",
                policy.display()
            )?;
        }
    }
    Ok(())
}
