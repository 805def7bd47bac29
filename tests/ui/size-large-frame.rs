#![deny(warnings)]

#[rae_macros::domain]
mod d {
    state! {
        /// Robots.
        type Robot = { r1 };
        /// How far robot `r` has gone.
        odometer(r: Robot) -> i32 in 0..=1000 = 0;
    }
    action! {
        /// Drive `r` by `n`.
        drive(r: Robot, n: i32 in 0..=1000);
    }
    task! {
        /// Keep `r` going.
        go(r: Robot);
    }
    method! {
        /// 64 locals of 4 bytes: a frame of 260 bytes, past the note.
        m_go(r: Robot) for go(r) {
            let x0: i32 = 0;
            let x1: i32 = 0;
            let x2: i32 = 0;
            let x3: i32 = 0;
            let x4: i32 = 0;
            let x5: i32 = 0;
            let x6: i32 = 0;
            let x7: i32 = 0;
            let x8: i32 = 0;
            let x9: i32 = 0;
            let x10: i32 = 0;
            let x11: i32 = 0;
            let x12: i32 = 0;
            let x13: i32 = 0;
            let x14: i32 = 0;
            let x15: i32 = 0;
            let x16: i32 = 0;
            let x17: i32 = 0;
            let x18: i32 = 0;
            let x19: i32 = 0;
            let x20: i32 = 0;
            let x21: i32 = 0;
            let x22: i32 = 0;
            let x23: i32 = 0;
            let x24: i32 = 0;
            let x25: i32 = 0;
            let x26: i32 = 0;
            let x27: i32 = 0;
            let x28: i32 = 0;
            let x29: i32 = 0;
            let x30: i32 = 0;
            let x31: i32 = 0;
            let x32: i32 = 0;
            let x33: i32 = 0;
            let x34: i32 = 0;
            let x35: i32 = 0;
            let x36: i32 = 0;
            let x37: i32 = 0;
            let x38: i32 = 0;
            let x39: i32 = 0;
            let x40: i32 = 0;
            let x41: i32 = 0;
            let x42: i32 = 0;
            let x43: i32 = 0;
            let x44: i32 = 0;
            let x45: i32 = 0;
            let x46: i32 = 0;
            let x47: i32 = 0;
            let x48: i32 = 0;
            let x49: i32 = 0;
            let x50: i32 = 0;
            let x51: i32 = 0;
            let x52: i32 = 0;
            let x53: i32 = 0;
            let x54: i32 = 0;
            let x55: i32 = 0;
            let x56: i32 = 0;
            let x57: i32 = 0;
            let x58: i32 = 0;
            let x59: i32 = 0;
            let x60: i32 = 0;
            let x61: i32 = 0;
            let x62: i32 = 0;
            let x63: i32 = 0;
            drive(r, x0)
        }
    }
}

fn main() {}
