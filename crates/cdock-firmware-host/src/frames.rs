//! The stack frame of every function of the Thumb-2 image, read from its prologue (the
//! instructions that lower the stack pointer before the function's first branch): `push`
//! / `push.w` / `str rX, [sp, #-4]!` (4 bytes a register), `vpush` (8 bytes a double
//! register), `sub sp, #imm`, `sub.w` / `subw sp, sp, #imm` and `sub.w sp, sp, rX` with
//! `rX` loaded by `movw` / `movt`. This is the frame the compiler allocates at entry;
//! Rust code on these targets allocates no stack after it (no `alloca`), so the frame is
//! the function's whole own use. A function whose prologue this does not recognise
//! counts 0 (none of the frames printed depends on it).

use object::{Object as _, ObjectSection as _, ObjectSymbol as _, SymbolKind};

/// A function and its frame.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// Demangled name without the hash.
    pub name: String,
    /// Bytes the prologue reserves.
    pub bytes: u64,
}

/// The frames of every function symbol of the ELF `data`, largest first.
pub fn frames(data: &[u8]) -> Result<Vec<Frame>, String> {
    let file = object::File::parse(data).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for sym in file.symbols() {
        if sym.kind() != SymbolKind::Text || sym.size() == 0 {
            continue;
        }
        let Some(index) = sym.section_index() else {
            continue;
        };
        let Ok(section) = file.section_by_index(index) else {
            continue;
        };
        let Ok(bytes) = section.data() else { continue };
        // Thumb symbols have bit 0 set.
        let start = (sym.address() & !1).saturating_sub(section.address());
        let end = start.saturating_add(sym.size());
        let (Ok(start), Ok(end)) = (usize::try_from(start), usize::try_from(end)) else {
            continue;
        };
        let Some(code) = bytes.get(start..end.min(bytes.len())) else {
            continue;
        };
        let name = demangle(sym.name().unwrap_or("?"));
        out.push(Frame {
            name,
            bytes: prologue_bytes(code),
        });
    }
    out.sort_by(|a, b| b.bytes.cmp(&a.bytes).then(a.name.cmp(&b.name)));
    out.dedup();
    Ok(out)
}

/// `ThumbExpandImm` of a 12-bit modified immediate (ARM ARM A5.3.2).
fn thumb_expand_imm(imm12: u32) -> u32 {
    let imm8 = imm12 & 0xFF;
    match (imm12 >> 8) & 0xF {
        0 => imm8,
        1 => imm8 | (imm8 << 16),
        2 => (imm8 << 8) | (imm8 << 24),
        3 => imm8 | (imm8 << 8) | (imm8 << 16) | (imm8 << 24),
        _ => (0x80 | (imm12 & 0x7F)).rotate_right(imm12 >> 7),
    }
}

/// Bytes reserved by the prologue of `code` (Thumb-2, little endian), scanned up to the
/// first branch or 24 instructions.
pub fn prologue_bytes(code: &[u8]) -> u64 {
    let half = |i: usize| -> Option<u32> {
        let b = code.get(i..i + 2)?;
        Some(u32::from(u16::from_le_bytes([b[0], b[1]])))
    };
    let mut regs = [0_u32; 16];
    let mut total = 0_u64;
    let mut pc = 0;
    for _ in 0..24 {
        let Some(hw1) = half(pc) else { break };
        let wide = matches!(hw1 >> 11, 0b11101..=0b11111);
        if !wide {
            pc += 2;
            if hw1 & 0xFE00 == 0xB400 {
                // PUSH (T1): r0-r7 and LR.
                total += 4 * u64::from((hw1 & 0x1FF).count_ones());
            } else if hw1 & 0xFF80 == 0xB080 {
                // SUB SP, SP, #imm7 * 4 (T1).
                total += 4 * u64::from(hw1 & 0x7F);
            } else if hw1 & 0xF000 == 0xD000 || hw1 & 0xF800 == 0xE000 || hw1 & 0xFF00 == 0x4700 {
                // B<c>, B, BX/BLX: the prologue is over.
                break;
            } else if hw1 & 0xF500 == 0xB100 {
                // CBZ/CBNZ.
                break;
            }
            continue;
        }
        let Some(hw2) = half(pc + 2) else { break };
        pc += 4;
        let i = (hw1 >> 10) & 1;
        let imm3 = (hw2 >> 12) & 7;
        let imm8 = hw2 & 0xFF;
        if hw1 == 0xE92D {
            // PUSH.W (STMDB SP!, T2).
            total += 4 * u64::from((hw2 & 0x5FFF).count_ones());
        } else if hw1 == 0xF84D && hw2 & 0x0FFF == 0x0D04 {
            // STR Rt, [SP, #-4]! (T4): PUSH of one register.
            total += 4;
        } else if hw1 & 0xFFBF == 0xED2D && hw2 & 0x0F00 == 0x0B00 {
            // VPUSH of double registers (T1): imm8 words.
            total += 4 * u64::from(imm8);
        } else if hw1 & 0xFFBF == 0xED2D && hw2 & 0x0F00 == 0x0A00 {
            // VPUSH of single registers (T2).
            total += 4 * u64::from(imm8);
        } else if hw1 & 0xFBEF == 0xF1AD && hw2 & 0x8F00 == 0x0D00 {
            // SUB.W SP, SP, #const (T3).
            total += u64::from(thumb_expand_imm((i << 11) | (imm3 << 8) | imm8));
        } else if hw1 & 0xFBFF == 0xF2AD && hw2 & 0x8F00 == 0x0D00 {
            // SUBW SP, SP, #imm12 (T4).
            total += u64::from((i << 11) | (imm3 << 8) | imm8);
        } else if hw1 & 0xFBF0 == 0xF240 {
            // MOVW Rd, #imm16.
            let imm4 = hw1 & 0xF;
            let rd = ((hw2 >> 8) & 0xF) as usize;
            if let Some(r) = regs.get_mut(rd) {
                *r = (imm4 << 12) | (i << 11) | (imm3 << 8) | imm8;
            }
        } else if hw1 & 0xFBF0 == 0xF2C0 {
            // MOVT Rd, #imm16.
            let imm4 = hw1 & 0xF;
            let rd = ((hw2 >> 8) & 0xF) as usize;
            if let Some(r) = regs.get_mut(rd) {
                *r = (*r & 0xFFFF) | (((imm4 << 12) | (i << 11) | (imm3 << 8) | imm8) << 16);
            }
        } else if hw1 & 0xFFEF == 0xEBAD && hw2 & 0x8F00 == 0x0D00 && hw2 & 0x00F0 == 0 {
            // SUB.W SP, SP, Rm (T1, no shift).
            total += u64::from(regs.get((hw2 & 0xF) as usize).copied().unwrap_or(0));
        } else if hw1 & 0xF800 == 0xF000 && hw2 & 0x8000 == 0x8000 {
            // BL / B.W / B<c>.W: the prologue is over.
            break;
        }
    }
    total
}

/// A Rust legacy (`_ZN...E`) symbol name, demangled without its hash; other names as
/// they are.
pub fn demangle(name: &str) -> String {
    let Some(mut rest) = name.strip_prefix("_ZN") else {
        return name.to_string();
    };
    let mut parts = Vec::new();
    while let Some(digits) = rest.find(|c: char| !c.is_ascii_digit()).filter(|&d| d > 0) {
        let Ok(len) = rest[..digits].parse::<usize>() else {
            break;
        };
        let Some(part) = rest.get(digits..digits + len) else {
            break;
        };
        parts.push(part);
        rest = &rest[digits + len..];
    }
    if parts
        .last()
        .is_some_and(|p| p.len() == 17 && p.starts_with('h'))
    {
        parts.pop();
    }
    let joined = parts
        .iter()
        .map(|p| {
            p.strip_prefix('_')
                .filter(|s| s.starts_with('$'))
                .unwrap_or(p)
        })
        .collect::<Vec<_>>()
        .join("::");
    [
        ("$LT$", "<"),
        ("$GT$", ">"),
        ("$u20$", " "),
        ("$C$", ","),
        ("$RF$", "&"),
        ("$BP$", "*"),
        ("$u7b$", "{"),
        ("$u7d$", "}"),
        ("$u5b$", "["),
        ("$u5d$", "]"),
        ("$u27$", "'"),
        ("..", "::"),
    ]
    .iter()
    .fold(joined, |s, (from, to)| s.replace(from, to))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn code(halfwords: &[u16]) -> Vec<u8> {
        halfwords.iter().flat_map(|h| h.to_le_bytes()).collect()
    }

    /// Hand-assembled prologues (encodings from the ARMv7-M ARM): `push {r4-r7, lr}`
    /// (5 registers), `push.w {r8-r11}` (4), `vpush {d8-d15}` (8 doubles), `sub sp, #40`,
    /// `sub.w sp, sp, #117248`, `subw sp, sp, #2052`, `movw r6, #9536` + `sub.w sp, sp,
    /// r6`, then a `bl` that ends the scan (a `sub sp, #8` after it does not count).
    #[test]
    fn prologues_by_hand() {
        // push {r4, r5, r6, r7, lr}
        assert_eq!(prologue_bytes(&code(&[0xB5F0])), 20);
        // push.w {r8, r9, r10, r11}
        assert_eq!(prologue_bytes(&code(&[0xE92D, 0x0F00])), 16);
        // vpush {d8-d15}: imm8 = 16 words
        assert_eq!(prologue_bytes(&code(&[0xED2D, 0x8B10])), 64);
        // sub sp, #40
        assert_eq!(prologue_bytes(&code(&[0xB08A])), 40);
        // sub.w sp, sp, #117248 = 0x1CA00 = 0xE5 ror 23
        let imm12 = (23_u32 << 7) | (0xE5 & 0x7F);
        assert_eq!(thumb_expand_imm(imm12), 117_248);
        let hw1 = 0xF1AD | (((imm12 >> 11) as u16) << 10);
        let hw2 = (((imm12 >> 8) & 7) as u16) << 12 | 0x0D00 | (imm12 & 0xFF) as u16;
        assert_eq!(prologue_bytes(&code(&[hw1, hw2])), 117_248);
        // subw sp, sp, #2052 = 0x804: i = 1, imm3 = 0, imm8 = 4
        assert_eq!(prologue_bytes(&code(&[0xF6AD, 0x0D04])), 2052);
        // movw r6, #9536 (0x2540: imm4 = 2, i = 0, imm3 = 5, imm8 = 0x40); sub.w sp, sp, r6
        assert_eq!(
            prologue_bytes(&code(&[0xF242, 0x5640, 0xEBAD, 0x0D06])),
            9536
        );
        // push {r7, lr}; bl ...; sub sp, #8
        assert_eq!(prologue_bytes(&code(&[0xB580, 0xF000, 0xF800, 0xB082])), 8);
    }

    #[test]
    fn demangles_legacy_names() {
        assert_eq!(
            demangle("_ZN10cdock_core10allocation6search6search17h98d90de9a03b8aa2E"),
            "cdock_core::allocation::search::search"
        );
        assert_eq!(
            demangle(
                "_ZN47_$LT$cdock_core..A$u20$as$u20$cdock_core..B$GT$5solve17h7d8ee4b1810cb2b7E"
            ),
            "<cdock_core::A as cdock_core::B>::solve"
        );
        assert_eq!(demangle("memcpy"), "memcpy");
    }
}
