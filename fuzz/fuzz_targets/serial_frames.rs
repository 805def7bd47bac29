//! Arbitrary bytes on the serial line: the accumulator, the CRC, the message decoder and the
//! link must never panic, and every message they deliver must encode back to itself.
#![no_main]

mod common;

use domains::fetch::Domain as Fetch;
use libfuzzer_sys::fuzz_target;
use rae_core::wire::link::Link;
use rae_core::wire::serial::Serial;
use rae_core::wire::transport;
use rae_core::wire::Message;
use rae_core::Platform;

fuzz_target!(|data: &[u8]| {
    let mut serial: Serial<common::Bytes<'_>, 32> = Serial::new(common::Bytes(data));
    while let Some(got) = transport::receive::<Fetch, _>(&mut serial) {
        if let Ok(m) = got {
            let mut buf = [0u8; 32];
            let n = m
                .encode(&mut buf)
                .expect("a decoded message fits its maximum size");
            assert_eq!(Message::<Fetch>::decode(&buf[..n]), Ok(m));
        }
    }
    // The same bytes through a whole link, which also acts on what it decodes.
    let mut link: Link<Fetch, Serial<common::Bytes<'_>, 32>> =
        Link::new(Serial::new(common::Bytes(data)));
    while link.poll().is_some() {}
    link.tick();
});
