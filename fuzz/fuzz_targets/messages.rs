//! Arbitrary payloads in valid frames (COBS and CRC right), so the message decoder and the
//! link's handling of what it decodes are reached on every run: never a panic, and every
//! message decoded encodes back to itself.
#![no_main]

mod common;

use domains::fetch::Domain as Fetch;
use libfuzzer_sys::fuzz_target;
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::Message;
use rae_core::Platform;

/// CRC-16/IBM-3740, as the frames carry it (big-endian after the payload).
fn crc(bytes: &[u8]) -> u16 {
    let mut c: u16 = 0xFFFF;
    for b in bytes {
        c ^= (*b as u16) << 8;
        for _ in 0..8 {
            c = if c & 0x8000 != 0 { (c << 1) ^ 0x1021 } else { c << 1 };
        }
    }
    c
}

fuzz_target!(|data: &[u8]| {
    // The first message says hello so the link accepts the rest.
    let mut stream = Vec::new();
    let mut hello = [0u8; 8];
    let n = Message::<Fetch>::Hello { hash: <Fetch as rae_core::Domain>::HASH }.encode(&mut hello).unwrap();
    for payload in std::iter::once(&hello[..n]).chain(data.split(|b| *b == 0xFF)) {
        if let Ok(m) = Message::<Fetch>::decode(payload) {
            let mut buf = [0u8; 32];
            let k = m.encode(&mut buf).expect("a decoded message fits its maximum size");
            assert_eq!(Message::<Fetch>::decode(&buf[..k]), Ok(m));
        }
        let mut raw = payload.to_vec();
        raw.extend_from_slice(&crc(payload).to_be_bytes());
        let mut out = vec![0u8; cobs::max_encoding_length(raw.len()) + 1];
        let len = cobs::encode(&raw, &mut out);
        stream.extend_from_slice(&out[..len]);
        stream.push(0);
    }
    let mut link: Link<Fetch, Serial<common::Bytes<'_>, 32>> = Link::new(Serial::new(common::Bytes(&stream)), 4);
    while link.poll().is_some() {}
    link.tick();
});
