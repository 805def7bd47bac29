//! The STM32F4's CAN1 (bxCAN, RM0090 §32) as an `embedded-can` controller: standard and
//! extended data frames through the three transmit mailboxes and receive FIFO 0, every frame
//! accepted (the link filters by node itself).
//!
//! Our own, rather than the `bxcan` crate's, because that one links three panics on paths a
//! board cannot rule out: a received frame whose DLC is 9 to 15 (legal on the wire for an
//! 8-byte classic frame) slices its 8-byte buffer past its end, a transmit mailbox code read
//! as 3 is `unreachable!`, and enabling a filter bank asserts against a count read from a
//! register. Here each of those is a clamp or a refusal.

use core::ptr::{read_volatile, write_volatile};
use embedded_can::{ErrorKind, ExtendedId, Id, StandardId};

/// CAN1's register block on the STM32F4 (RM0090 §2.3).
const CAN1: usize = 0x4000_6400;

// Register offsets (RM0090 §32.9.5).
const MCR: usize = 0x000;
const MSR: usize = 0x004;
const TSR: usize = 0x008;
const RF0R: usize = 0x00C;
const BTR: usize = 0x01C;
/// The first transmit mailbox; each is 16 bytes: TIR, TDTR, TDLR, TDHR.
const TX_MAILBOX: usize = 0x180;
/// Receive FIFO 0's output mailbox: RIR, RDTR, RDLR, RDHR.
const RX_FIFO0: usize = 0x1B0;
const FMR: usize = 0x200;
const FM1R: usize = 0x204;
const FS1R: usize = 0x20C;
const FFA1R: usize = 0x214;
const FA1R: usize = 0x21C;
/// Filter bank 0's two registers: identifier and mask.
const F0R1: usize = 0x240;
const F0R2: usize = 0x244;

// Bits.
const MCR_INRQ: u32 = 1 << 0;
const MCR_SLEEP: u32 = 1 << 1;
/// Mailboxes leave in the order they were filled, not by identifier: the link's messages go
/// out as sent.
const MCR_TXFP: u32 = 1 << 2;
/// Bus-off is left by the hardware once the bus has been quiet, as `bxcan` also sets.
const MCR_ABOM: u32 = 1 << 6;
const MSR_INAK: u32 = 1 << 0;
const MSR_SLAK: u32 = 1 << 1;
const TSR_TME_ALL: u32 = 0b111 << 26;
const TSR_CODE_SHIFT: u32 = 24;
const RF0R_FMP: u32 = 0b11;
const RF0R_FOVR: u32 = 1 << 4;
const RF0R_RFOM: u32 = 1 << 5;
const IR_TXRQ: u32 = 1 << 0;
const IR_RTR: u32 = 1 << 1;
const IR_IDE: u32 = 1 << 2;
const FMR_FINIT: u32 = 1 << 0;
/// Filter bank 0 in FS1R, FM1R, FFA1R and FA1R.
const BANK0: u32 = 1 << 0;

/// The data bytes of a classic frame.
const DATA_SIZE: usize = 8;

fn read(offset: usize) -> u32 {
    // SAFETY: `offset` is one of the register offsets above, inside CAN1's block, which only
    // this module touches.
    unsafe { read_volatile((CAN1 + offset) as *const u32) }
}

fn write(offset: usize, value: u32) {
    // SAFETY: as in `read`.
    unsafe { write_volatile((CAN1 + offset) as *mut u32, value) }
}

fn modify(offset: usize, clear: u32, set: u32) {
    write(offset, read(offset) & !clear | set);
}

/// A classic CAN frame as CAN1 sends and receives it.
#[derive(Clone, Copy, Debug)]
pub struct Frame {
    id: Id,
    remote: bool,
    /// The data length, at most [`DATA_SIZE`].
    len: u8,
    data: [u8; DATA_SIZE],
}

impl embedded_can::Frame for Frame {
    fn new(id: impl Into<Id>, data: &[u8]) -> Option<Self> {
        let mut bytes = [0; DATA_SIZE];
        bytes.get_mut(..data.len())?.copy_from_slice(data);
        Some(Frame {
            id: id.into(),
            remote: false,
            len: data.len() as u8,
            data: bytes,
        })
    }

    fn new_remote(id: impl Into<Id>, dlc: usize) -> Option<Self> {
        (dlc <= DATA_SIZE).then(|| Frame {
            id: id.into(),
            remote: true,
            len: dlc as u8,
            data: [0; DATA_SIZE],
        })
    }

    fn is_extended(&self) -> bool {
        matches!(self.id, Id::Extended(_))
    }

    fn is_remote_frame(&self) -> bool {
        self.remote
    }

    fn id(&self) -> Id {
        self.id
    }

    fn dlc(&self) -> usize {
        usize::from(self.len)
    }

    fn data(&self) -> &[u8] {
        if self.remote {
            return &[];
        }
        // `len` is at most 8 wherever a frame is made; `get` keeps that from being a panic.
        self.data.get(..usize::from(self.len)).unwrap_or(&[])
    }
}

/// Receive FIFO 0 overflowed: at least one frame was lost.
#[derive(Clone, Copy, Debug)]
pub struct Overrun;

impl embedded_can::Error for Overrun {
    fn kind(&self) -> ErrorKind {
        ErrorKind::Overrun
    }
}

/// CAN1, set up and synchronised with the bus.
pub struct Can1(());

impl Can1 {
    /// Configures CAN1 with bit timing `btr` (CAN_BTR, RM0090 §32.9.2) and every frame accepted
    /// into FIFO 0, and waits for the bus to be idle (11 recessive bits). Its clock and pins
    /// must be set up; call it once.
    pub fn enable(btr: u32) -> Self {
        // Initialisation mode, out of the sleep mode it resets to.
        modify(MCR, MCR_SLEEP, MCR_INRQ);
        while read(MSR) & (MSR_INAK | MSR_SLAK) != MSR_INAK {}
        modify(MCR, 0, MCR_TXFP | MCR_ABOM);
        // Normal mode (no silent or loop-back bit), the timing fields as given.
        write(BTR, btr & 0x037F_03FF);

        // Filter bank 0: one 32-bit mask of zeros, so every identifier matches, into FIFO 0.
        modify(FMR, 0, FMR_FINIT);
        modify(FA1R, BANK0, 0);
        modify(FS1R, 0, BANK0);
        modify(FM1R, BANK0, 0);
        modify(FFA1R, BANK0, 0);
        write(F0R1, 0);
        write(F0R2, 0);
        modify(FA1R, 0, BANK0);
        modify(FMR, FMR_FINIT, 0);

        // Leaving initialisation mode waits for the bus to be idle.
        modify(MCR, MCR_INRQ, 0);
        while read(MSR) & MSR_INAK != 0 {}
        Can1(())
    }
}

impl embedded_can::nb::Can for Can1 {
    type Frame = Frame;
    type Error = Overrun;

    /// Fills the next empty mailbox; with none empty, [`nb::Error::WouldBlock`]. No pending
    /// frame is ever replaced (the mailboxes are in order of request, see [`MCR_TXFP`]).
    fn transmit(&mut self, frame: &Frame) -> nb::Result<Option<Frame>, Overrun> {
        let tsr = read(TSR);
        if tsr & TSR_TME_ALL == 0 {
            return Err(nb::Error::WouldBlock);
        }
        // CODE names an empty mailbox when there is one: 0 to 2; anything else is refused.
        let mailbox = match (tsr >> TSR_CODE_SHIFT) & 0b11 {
            code @ 0..=2 => TX_MAILBOX + 16 * code as usize,
            _ => return Err(nb::Error::WouldBlock),
        };
        let [d0, d1, d2, d3, d4, d5, d6, d7] = frame.data;
        write(mailbox + 4, u32::from(frame.len));
        write(mailbox + 8, u32::from_le_bytes([d0, d1, d2, d3]));
        write(mailbox + 12, u32::from_le_bytes([d4, d5, d6, d7]));
        let id = match frame.id {
            Id::Standard(id) => u32::from(id.as_raw()) << 21,
            Id::Extended(id) => id.as_raw() << 3 | IR_IDE,
        };
        let rtr = if frame.remote { IR_RTR } else { 0 };
        write(mailbox, id | rtr | IR_TXRQ);
        Ok(None)
    }

    fn receive(&mut self) -> nb::Result<Frame, Overrun> {
        let rf0r = read(RF0R);
        if rf0r & RF0R_FMP == 0 {
            return Err(nb::Error::WouldBlock);
        }
        if rf0r & RF0R_FOVR != 0 {
            // Cleared by writing 1; the frames still in the FIFO come with the next calls.
            write(RF0R, RF0R_FOVR);
            return Err(nb::Error::Other(Overrun));
        }
        let rir = read(RX_FIFO0);
        let id = if rir & IR_IDE != 0 {
            Id::Extended(ExtendedId::new(rir >> 3).unwrap_or(ExtendedId::ZERO))
        } else {
            Id::Standard(StandardId::new((rir >> 21) as u16).unwrap_or(StandardId::ZERO))
        };
        // A DLC of 9 to 15 is legal on the wire and means 8 bytes (ISO 11898-1).
        let len = (read(RX_FIFO0 + 4) & 0xF).min(DATA_SIZE as u32) as u8;
        let [d0, d1, d2, d3] = read(RX_FIFO0 + 8).to_le_bytes();
        let [d4, d5, d6, d7] = read(RX_FIFO0 + 12).to_le_bytes();
        // Releases the mailbox for the FIFO's next frame.
        write(RF0R, RF0R_RFOM);
        Ok(Frame {
            id,
            remote: rir & IR_RTR != 0,
            len,
            data: [d0, d1, d2, d3, d4, d5, d6, d7],
        })
    }
}
