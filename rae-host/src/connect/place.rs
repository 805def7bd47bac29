//! Where the controller is, as the command line names it: a serial device, a TCP address, or a
//! CAN bus (an SLCAN adapter, or a Linux SocketCAN interface).
//!
//! One grammar for every command that reaches a controller ([`Where`]'s `FromStr`), so a
//! misspelt place is answered the same way everywhere, with the forms that are accepted.

use std::fmt;
use std::str::FromStr;

/// A byte stream to the controller.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Stream {
    /// A serial device such as `/dev/ttyUSB0`, opened at the `--baud` rate.
    Serial(String),
    /// A TCP address, HOST:PORT: QEMU's `-serial tcp:...` socket, or a serial-to-TCP bridge.
    Tcp(String),
}

/// Where the controller is, and how messages travel to it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Where {
    /// Serial frames (COBS, CRC-16) over a byte stream: rae-core's `Serial` transport.
    Frames(Stream),
    /// CAN frames as bare SLCAN lines over a byte stream, as a USB-CAN adapter speaks them:
    /// rae-core's `Slcan` under its CAN transport.
    Slcan(Stream),
    /// A Linux SocketCAN interface such as `can0` (rae-host's feature `socketcan`).
    SocketCan(String),
}

/// Every form [`Where`] accepts, as a usage message names them.
pub const FORMS: &str =
    "serial:DEVICE, tcp:HOST:PORT, slcan:DEVICE, slcan:tcp:HOST:PORT, socketcan:IFACE";

/// The forms that name a CAN bus, for `--can`.
pub const CAN_FORMS: &str = "slcan:DEVICE, slcan:tcp:HOST:PORT, socketcan:IFACE";

/// A place that could not be read: what was given, what is wrong with it, and the forms that
/// would have been accepted.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct BadPlace {
    spec: String,
    why: String,
    forms: &'static str,
}

impl BadPlace {
    fn new(spec: &str, why: impl Into<String>, forms: &'static str) -> Self {
        BadPlace {
            spec: spec.to_string(),
            why: why.into(),
            forms,
        }
    }
}

impl fmt::Display for BadPlace {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "`{}`: {}; accepted: {}", self.spec, self.why, self.forms)
    }
}

impl std::error::Error for BadPlace {}

impl FromStr for Where {
    type Err = BadPlace;

    fn from_str(spec: &str) -> Result<Self, BadPlace> {
        let bad = |why: &str| BadPlace::new(spec, why, FORMS);
        let (kind, rest) = spec
            .split_once(':')
            .ok_or_else(|| bad("no kind of place before a `:`"))?;
        match kind {
            "serial" => Ok(Where::Frames(Stream::Serial(device(rest).map_err(bad)?))),
            "tcp" => Ok(Where::Frames(Stream::Tcp(address(rest).map_err(bad)?))),
            "slcan" => match rest.strip_prefix("tcp:") {
                Some(addr) => Ok(Where::Slcan(Stream::Tcp(address(addr).map_err(bad)?))),
                None => Ok(Where::Slcan(Stream::Serial(device(rest).map_err(bad)?))),
            },
            "socketcan" => socketcan(rest).map_err(bad),
            other => Err(bad(&format!("`{other}` is not a kind of place"))),
        }
    }
}

impl Where {
    /// Whether this place is a CAN bus.
    pub fn is_can(&self) -> bool {
        !matches!(self, Where::Frames(_))
    }
}

impl fmt::Display for Where {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let stream = |s: &Stream| match s {
            Stream::Serial(path) => path.clone(),
            Stream::Tcp(addr) => format!("tcp:{addr}"),
        };
        match self {
            Where::Frames(s) => write!(f, "{}", stream(s)),
            Where::Slcan(s) => write!(f, "slcan:{}", stream(s)),
            Where::SocketCan(iface) => write!(f, "socketcan:{iface}"),
        }
    }
}

/// `--can`'s value: a place that is a CAN bus.
pub fn can(spec: &str) -> Result<Where, BadPlace> {
    match spec.parse::<Where>() {
        Ok(place) if place.is_can() => Ok(place),
        Ok(_) => Err(BadPlace::new(spec, "not a CAN bus", CAN_FORMS)),
        Err(e) => Err(BadPlace {
            forms: CAN_FORMS,
            ..e
        }),
    }
}

/// `--tcp`'s value: HOST:PORT.
pub fn tcp(spec: &str) -> Result<String, BadPlace> {
    address(spec).map_err(|why| BadPlace::new(spec, why, "HOST:PORT"))
}

fn device(path: &str) -> Result<String, &'static str> {
    if path.is_empty() {
        Err("no device after the `:`")
    } else {
        Ok(path.to_string())
    }
}

/// HOST:PORT with a host and a port number; IPv6 hosts in brackets, `[::1]:4444`.
fn address(addr: &str) -> Result<String, &'static str> {
    let (host, port) = addr.rsplit_once(':').ok_or("no `:PORT` in the address")?;
    if host.is_empty() {
        return Err("no host before the port");
    }
    port.parse::<u16>()
        .map_err(|_| "the port is not a number from 0 to 65535")?;
    Ok(addr.to_string())
}

/// A network interface's name: the kernel's limit is 15 bytes, no `/`, no white space.
fn socketcan(iface: &str) -> Result<Where, &'static str> {
    if iface.is_empty() || iface.len() > 15 || iface.contains(['/', ' ', '\t', ':']) {
        return Err("not a network interface's name (at most 15 characters, no `/`)");
    }
    if cfg!(all(feature = "socketcan", target_os = "linux")) {
        Ok(Where::SocketCan(iface.to_string()))
    } else {
        Err("SocketCAN needs rae-host built on Linux with `--features socketcan`")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_form_reads_as_its_place() {
        let serial = |p: &str| Stream::Serial(p.to_string());
        let tcp = |a: &str| Stream::Tcp(a.to_string());
        let cases = [
            ("serial:/dev/ttyUSB0", Where::Frames(serial("/dev/ttyUSB0"))),
            ("tcp:127.0.0.1:4444", Where::Frames(tcp("127.0.0.1:4444"))),
            ("tcp:[::1]:4444", Where::Frames(tcp("[::1]:4444"))),
            ("slcan:/dev/ttyACM0", Where::Slcan(serial("/dev/ttyACM0"))),
            ("slcan:tcp:localhost:9", Where::Slcan(tcp("localhost:9"))),
        ];
        for (spec, place) in cases {
            assert_eq!(spec.parse::<Where>(), Ok(place.clone()), "{spec}");
            let again = match &place {
                Where::Frames(Stream::Serial(p)) => format!("serial:{p}"),
                _ => place.to_string(),
            };
            assert_eq!(again.parse::<Where>(), Ok(place), "{spec} shown as {again}");
        }
    }

    #[test]
    fn a_bad_spec_says_why_and_names_the_accepted_forms() {
        for (spec, why) in [
            ("ttyUSB0", "no kind of place"),
            ("usb:/dev/ttyUSB0", "`usb` is not a kind of place"),
            ("serial:", "no device"),
            ("tcp:localhost", "no `:PORT`"),
            ("tcp::4444", "no host"),
            ("tcp:localhost:http", "port is not a number"),
            ("slcan:tcp:host:99999", "port is not a number"),
            ("socketcan:", "interface"),
            ("socketcan:a/b", "interface"),
        ] {
            let e = spec.parse::<Where>().unwrap_err().to_string();
            assert!(e.starts_with(&format!("`{spec}`: ")), "{e}");
            assert!(e.contains(why), "{spec}: {e}");
            assert!(e.ends_with(FORMS), "{e}");
        }
    }

    #[test]
    fn can_takes_only_a_bus_and_names_the_bus_forms() {
        assert!(can("slcan:/dev/ttyACM0").is_ok());
        let e = can("serial:/dev/ttyUSB0").unwrap_err().to_string();
        assert!(e.contains("not a CAN bus") && e.ends_with(CAN_FORMS), "{e}");
        let e = can("can0").unwrap_err().to_string();
        assert!(e.ends_with(CAN_FORMS), "{e}");
    }

    #[test]
    fn socketcan_is_there_only_with_its_feature() {
        let got = "socketcan:can0".parse::<Where>();
        if cfg!(all(feature = "socketcan", target_os = "linux")) {
            assert_eq!(got, Ok(Where::SocketCan("can0".into())));
        } else {
            let e = got.unwrap_err().to_string();
            assert!(e.contains("--features socketcan"), "{e}");
        }
    }
}
