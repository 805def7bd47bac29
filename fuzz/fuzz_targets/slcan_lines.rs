//! Arbitrary bytes as SLCAN lines, then CAN frames into messages: never a panic.
#![no_main]

mod common;

use domains::fetch::Domain as Fetch;
use libfuzzer_sys::fuzz_target;
use rae_core::wire::can::CanBus;
use rae_core::wire::slcan::Slcan;
use rae_core::wire::transport;

fuzz_target!(|data: &[u8]| {
    let mut bus = CanBus::new(Slcan::new(common::Bytes(data)), 1);
    for _ in 0..data.len() + 1 {
        if transport::receive::<Fetch, _>(&mut bus).is_none() {
            break;
        }
    }
});
