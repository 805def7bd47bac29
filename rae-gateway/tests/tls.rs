//! Who may connect at all: the gateway listens on Zenoh's TLS with client certificates
//! (mutual TLS), so a client is let in only with a certificate the fleet's authority signed.
//! The certificates are test ones, checked in under `tests/tls` (`make.sh` made them). A
//! stranger (a certificate of another authority), a client with none, and one speaking plain
//! TCP are not let in; the manager's task is answered; the gateway, stopped, counts that only
//! that task reached a controller.
#![cfg(feature = "tls")]

use serde_json::json;
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::Duration;
use zenoh::query::ConsolidationMode;

const LISTEN: &str = "tls/127.0.0.1:7491";

fn cert(name: &str) -> String {
    let p: PathBuf = [env!("CARGO_MANIFEST_DIR"), "tests", "tls", name]
        .iter()
        .collect();
    p.to_str().unwrap().to_string()
}

/// The gateway's configuration: its certificate, and mutual TLS against the authority.
fn write_config(dir: &Path) -> PathBuf {
    let config = json!({ "transport": { "link": { "tls": {
        "root_ca_certificate": cert("ca.pem"),
        "listen_private_key": cert("gateway-key.pem"),
        "listen_certificate": cert("gateway.pem"),
        "enable_mtls": true,
    }}}});
    let path = dir.join("gateway-tls.json5");
    std::fs::write(&path, config.to_string()).unwrap();
    path
}

/// A client at `endpoint` that trusts the fleet's authority and shows certificate `name`, if
/// any.
async fn client(endpoint: &str, name: Option<&str>) -> zenoh::Result<zenoh::Session> {
    let mut c = rae_gateway::cli::config(None, "client", None, Some(endpoint)).unwrap();
    let mut set = |k: &str, v: String| c.insert_json5(k, &format!("{v:?}")).unwrap();
    set("transport/link/tls/root_ca_certificate", cert("ca.pem"));
    if let Some(n) = name {
        // Zenoh shows the client's certificate only with mTLS on at its end too.
        c.insert_json5("transport/link/tls/enable_mtls", "true")
            .unwrap();
        let mut set = |k: &str, v: String| c.insert_json5(k, &format!("{v:?}")).unwrap();
        set(
            "transport/link/tls/connect_private_key",
            cert(&format!("{n}-key.pem")),
        );
        set(
            "transport/link/tls/connect_certificate",
            cert(&format!("{n}.pem")),
        );
    }
    zenoh::open(c).await
}

#[tokio::test(flavor = "multi_thread", worker_threads = 2)]
async fn only_a_client_with_the_fleet_s_certificate_is_let_in() {
    zenoh::init_log_from_env_or("error");
    let dir = std::env::temp_dir().join(format!("rae-gateway-tls-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let config = write_config(&dir);
    let mut gateway = Command::new(env!("CARGO_BIN_EXE_rae-gateway"))
        .args(["serve", "--controllers", "2", "--listen", LISTEN])
        .args(["--seconds", "8", "--config"])
        .arg(&config)
        .stdout(Stdio::piped())
        .spawn()
        .unwrap();
    let mut lines = BufReader::new(gateway.stdout.take().unwrap()).lines();
    let first = lines.next().unwrap().unwrap();
    assert!(first.starts_with("gateway: serving 2"), "{first}");

    // A stranger's certificate, none, or no TLS at all: not let in, so nothing they would
    // send can reach a controller.
    assert!(client(LISTEN, Some("stranger")).await.is_err());
    assert!(client(LISTEN, None).await.is_err());
    assert!(client("tcp/127.0.0.1:7491", None).await.is_err());

    // The manager's certificate: let in, its task answered.
    let manager = client(LISTEN, Some("manager")).await.unwrap();
    let replies = manager
        .get("rae/robot0/tasks")
        .payload("fetch(r1, c1)")
        .consolidation(ConsolidationMode::None)
        .timeout(Duration::from_secs(5))
        .await
        .unwrap();
    let mut outcomes = 0;
    while let Ok(r) = replies.recv_async().await {
        outcomes += usize::from(r.result().is_ok());
    }
    assert_eq!(outcomes, 1);

    let last = lines.map(Result::unwrap).last().unwrap_or_default();
    let _ = gateway.wait();
    assert_eq!(last, "gateway: tasks 1, outcomes 1, refused 0, busy 0");
    let _ = std::fs::remove_dir_all(&dir);
}
