//! Arbitrary payloads in valid frames (COBS and CRC right), so the message decoder and the
//! link's handling of what it decodes are reached on every run: never a panic, and every
//! message decoded encodes back to itself.
#![no_main]

mod common;

use domains::fetch::Domain as Fetch;
use libfuzzer_sys::fuzz_target;
use rae_core::wire::frame;
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::Message;
use rae_core::Platform;

fuzz_target!(|data: &[u8]| {
    // The first message says hello so the link accepts the rest.
    let mut stream = Vec::new();
    let mut hello = [0u8; 8];
    let n = Message::<Fetch>::Hello {
        hash: <Fetch as rae_core::Domain>::HASH,
        session: 2,
        peer: 1,
    }
    .encode(&mut hello)
    .unwrap();
    for payload in std::iter::once(&hello[..n]).chain(data.split(|b| *b == 0xFF)) {
        if let Ok(m) = Message::<Fetch>::decode(payload) {
            let mut buf = [0u8; 32];
            let k = m
                .encode(&mut buf)
                .expect("a decoded message fits its maximum size");
            assert_eq!(Message::<Fetch>::decode(&buf[..k]), Ok(m));
        }
        // Framed by the core's own encoder, so the check is always right.
        let mut out = vec![0u8; frame::frame_size(payload.len())];
        let len = frame::encode(payload, &mut out).expect("the frame fits its computed size");
        stream.extend_from_slice(&out[..len]);
    }
    let mut link: Link<Fetch, Serial<common::Bytes<'_>, 32>> =
        Link::new(Serial::new(common::Bytes(&stream)));
    while link.poll().is_some() {}
    link.tick();
});
