//! The limits of this core for the force loop (issue 19): the throughput of every instruction
//! the pair loop is made of, measured, not taken from tables. `cargo bench --bench limits`.
//!
//! Each instruction runs 8 times per loop iteration with independent destinations (so the
//! number is its reciprocal throughput, not its latency), 2·10⁷ iterations, best of 5. The
//! core clock is measured the same way by a chain of dependent register adds (1 cycle each);
//! the numbers are cycles per instruction at that clock. AVX-512 only (the machines of this
//! project have it); elsewhere it says so and stops.

#[cfg(target_arch = "x86_64")]
mod x86 {
    use std::arch::asm;

    /// Directed work: `n` iterations of a chain of 8 dependent 1-cycle adds.
    #[inline(never)]
    pub fn clock_chain(n: u64) {
        // SAFETY: register-only arithmetic.
        unsafe {
            asm!(
                "xor {x}, {x}", "2:",
                "add {x}, {y}", "add {x}, {y}", "add {x}, {y}", "add {x}, {y}",
                "add {x}, {y}", "add {x}, {y}", "add {x}, {y}", "add {x}, {y}",
                "dec {n}", "jnz 2b",
                n = inout(reg) n => _, x = out(reg) _, y = in(reg) 3u64, options(nostack),
            );
        }
    }

    /// `$name(n, p)`: n iterations of the 8 given instructions (zmm16, zmm17: inputs; zmm0–7,
    /// k1–k6: outputs; `{p}`: a buffer of 520 bytes; `+ 8`: a load or store across two cache lines).
    macro_rules! throughput {
        ($name:ident, $($ins:literal),+ $(,)?) => {
            #[target_feature(enable = "avx512f,avx512bw,avx512vl,avx512dq")]
            #[inline(never)]
            pub unsafe fn $name(n: u64, p: *mut f64) {
                // SAFETY: the caller checked `Isa::avx512`; stores go to the first 520 bytes of p.
                unsafe {
                    asm!(
                        "/* {p} */", "vbroadcastsd zmm16, xmm9", "vbroadcastsd zmm17, xmm9", "2:",
                        $($ins,)+
                        "dec {n}", "jnz 2b",
                        n = inout(reg) n => _, p = in(reg) p, in("xmm9") 1.000001f64,
                        out("zmm0") _, out("zmm1") _, out("zmm2") _, out("zmm3") _,
                        out("zmm4") _, out("zmm5") _, out("zmm6") _, out("zmm7") _,
                        out("zmm16") _, out("zmm17") _, out("k1") _, out("k2") _,
                        out("k3") _, out("k4") _, out("k5") _, out("k6") _,
                        options(nostack),
                    );
                }
            }
        };
    }

    throughput!(
        t_vaddpd_zmm,
        "vaddpd zmm0, zmm16, zmm17",
        "vaddpd zmm1, zmm16, zmm17",
        "vaddpd zmm2, zmm16, zmm17",
        "vaddpd zmm3, zmm16, zmm17",
        "vaddpd zmm4, zmm16, zmm17",
        "vaddpd zmm5, zmm16, zmm17",
        "vaddpd zmm6, zmm16, zmm17",
        "vaddpd zmm7, zmm16, zmm17"
    );
    throughput!(
        t_vmulpd_zmm,
        "vmulpd zmm0, zmm16, zmm17",
        "vmulpd zmm1, zmm16, zmm17",
        "vmulpd zmm2, zmm16, zmm17",
        "vmulpd zmm3, zmm16, zmm17",
        "vmulpd zmm4, zmm16, zmm17",
        "vmulpd zmm5, zmm16, zmm17",
        "vmulpd zmm6, zmm16, zmm17",
        "vmulpd zmm7, zmm16, zmm17"
    );
    throughput!(
        t_vfmadd231pd_zmm,
        "vfmadd231pd zmm0, zmm16, zmm17",
        "vfmadd231pd zmm1, zmm16, zmm17",
        "vfmadd231pd zmm2, zmm16, zmm17",
        "vfmadd231pd zmm3, zmm16, zmm17",
        "vfmadd231pd zmm4, zmm16, zmm17",
        "vfmadd231pd zmm5, zmm16, zmm17",
        "vfmadd231pd zmm6, zmm16, zmm17",
        "vfmadd231pd zmm7, zmm16, zmm17"
    );
    throughput!(
        t_vsqrtpd_zmm,
        "vsqrtpd zmm0, zmm16",
        "vsqrtpd zmm1, zmm16",
        "vsqrtpd zmm2, zmm16",
        "vsqrtpd zmm3, zmm16",
        "vsqrtpd zmm4, zmm16",
        "vsqrtpd zmm5, zmm16",
        "vsqrtpd zmm6, zmm16",
        "vsqrtpd zmm7, zmm16"
    );
    throughput!(
        t_vdivpd_zmm,
        "vdivpd zmm0, zmm16, zmm17",
        "vdivpd zmm1, zmm16, zmm17",
        "vdivpd zmm2, zmm16, zmm17",
        "vdivpd zmm3, zmm16, zmm17",
        "vdivpd zmm4, zmm16, zmm17",
        "vdivpd zmm5, zmm16, zmm17",
        "vdivpd zmm6, zmm16, zmm17",
        "vdivpd zmm7, zmm16, zmm17"
    );
    throughput!(
        t_vsqrtps_ymm,
        "vsqrtps ymm0, ymm16",
        "vsqrtps ymm1, ymm16",
        "vsqrtps ymm2, ymm16",
        "vsqrtps ymm3, ymm16",
        "vsqrtps ymm4, ymm16",
        "vsqrtps ymm5, ymm16",
        "vsqrtps ymm6, ymm16",
        "vsqrtps ymm7, ymm16"
    );
    throughput!(
        t_vdivps_ymm,
        "vdivps ymm0, ymm16, ymm17",
        "vdivps ymm1, ymm16, ymm17",
        "vdivps ymm2, ymm16, ymm17",
        "vdivps ymm3, ymm16, ymm17",
        "vdivps ymm4, ymm16, ymm17",
        "vdivps ymm5, ymm16, ymm17",
        "vdivps ymm6, ymm16, ymm17",
        "vdivps ymm7, ymm16, ymm17"
    );
    throughput!(
        t_vsqrtps_zmm,
        "vsqrtps zmm0, zmm16",
        "vsqrtps zmm1, zmm16",
        "vsqrtps zmm2, zmm16",
        "vsqrtps zmm3, zmm16",
        "vsqrtps zmm4, zmm16",
        "vsqrtps zmm5, zmm16",
        "vsqrtps zmm6, zmm16",
        "vsqrtps zmm7, zmm16"
    );
    throughput!(
        t_vdivps_zmm,
        "vdivps zmm0, zmm16, zmm17",
        "vdivps zmm1, zmm16, zmm17",
        "vdivps zmm2, zmm16, zmm17",
        "vdivps zmm3, zmm16, zmm17",
        "vdivps zmm4, zmm16, zmm17",
        "vdivps zmm5, zmm16, zmm17",
        "vdivps zmm6, zmm16, zmm17",
        "vdivps zmm7, zmm16, zmm17"
    );
    throughput!(
        t_vrsqrt14pd_zmm,
        "vrsqrt14pd zmm0, zmm16",
        "vrsqrt14pd zmm1, zmm16",
        "vrsqrt14pd zmm2, zmm16",
        "vrsqrt14pd zmm3, zmm16",
        "vrsqrt14pd zmm4, zmm16",
        "vrsqrt14pd zmm5, zmm16",
        "vrsqrt14pd zmm6, zmm16",
        "vrsqrt14pd zmm7, zmm16"
    );
    throughput!(
        t_vcvtpd2ps_zmm,
        "vcvtpd2ps ymm0, zmm16",
        "vcvtpd2ps ymm1, zmm16",
        "vcvtpd2ps ymm2, zmm16",
        "vcvtpd2ps ymm3, zmm16",
        "vcvtpd2ps ymm4, zmm16",
        "vcvtpd2ps ymm5, zmm16",
        "vcvtpd2ps ymm6, zmm16",
        "vcvtpd2ps ymm7, zmm16"
    );
    throughput!(
        t_vcvtps2pd_ymm,
        "vcvtps2pd zmm0, ymm16",
        "vcvtps2pd zmm1, ymm16",
        "vcvtps2pd zmm2, ymm16",
        "vcvtps2pd zmm3, ymm16",
        "vcvtps2pd zmm4, ymm16",
        "vcvtps2pd zmm5, ymm16",
        "vcvtps2pd zmm6, ymm16",
        "vcvtps2pd zmm7, ymm16"
    );
    throughput!(
        t_vcmppd_zmm,
        "vcmplepd k1, zmm16, zmm17",
        "vcmplepd k2, zmm16, zmm17",
        "vcmplepd k3, zmm16, zmm17",
        "vcmplepd k4, zmm16, zmm17",
        "vcmplepd k5, zmm16, zmm17",
        "vcmplepd k6, zmm16, zmm17",
        "vcmplepd k1, zmm16, zmm17",
        "vcmplepd k2, zmm16, zmm17"
    );
    throughput!(
        t_vpcmpeqb_xmm,
        "vpcmpeqb k1, xmm16, xmm17",
        "vpcmpeqb k2, xmm16, xmm17",
        "vpcmpeqb k3, xmm16, xmm17",
        "vpcmpeqb k4, xmm16, xmm17",
        "vpcmpeqb k5, xmm16, xmm17",
        "vpcmpeqb k6, xmm16, xmm17",
        "vpcmpeqb k1, xmm16, xmm17",
        "vpcmpeqb k2, xmm16, xmm17"
    );
    throughput!(
        t_load_zmm,
        "vmovupd zmm0, [{p} + 0]",
        "vmovupd zmm1, [{p} + 64]",
        "vmovupd zmm2, [{p} + 128]",
        "vmovupd zmm3, [{p} + 192]",
        "vmovupd zmm4, [{p} + 256]",
        "vmovupd zmm5, [{p} + 320]",
        "vmovupd zmm6, [{p} + 384]",
        "vmovupd zmm7, [{p} + 448]"
    );
    throughput!(
        t_store_zmm,
        "vmovupd [{p} + 0], zmm16",
        "vmovupd [{p} + 64], zmm16",
        "vmovupd [{p} + 128], zmm16",
        "vmovupd [{p} + 192], zmm16",
        "vmovupd [{p} + 256], zmm16",
        "vmovupd [{p} + 320], zmm16",
        "vmovupd [{p} + 384], zmm16",
        "vmovupd [{p} + 448], zmm16"
    );
    throughput!(
        t_mix,
        "vmovupd zmm0, [{p} + 8]",
        "vmovupd zmm1, [{p} + 72]",
        "vmovupd [{p} + 264], zmm16",
        "vmovupd zmm2, [{p} + 136]",
        "vmovupd zmm3, [{p} + 200]",
        "vmovupd [{p} + 328], zmm16",
        "vmovupd zmm4, [{p} + 392]",
        "vmovupd zmm5, [{p} + 456]"
    );
    throughput!(
        t_load_split,
        "vmovupd zmm0, [{p} + 8]",
        "vmovupd zmm1, [{p} + 72]",
        "vmovupd zmm2, [{p} + 136]",
        "vmovupd zmm3, [{p} + 200]",
        "vmovupd zmm4, [{p} + 264]",
        "vmovupd zmm5, [{p} + 328]",
        "vmovupd zmm6, [{p} + 392]",
        "vmovupd zmm7, [{p} + 456]",
    );
    throughput!(
        t_store_split,
        "vmovupd [{p} + 8], zmm16",
        "vmovupd [{p} + 72], zmm16",
        "vmovupd [{p} + 136], zmm16",
        "vmovupd [{p} + 200], zmm16",
        "vmovupd [{p} + 264], zmm16",
        "vmovupd [{p} + 328], zmm16",
        "vmovupd [{p} + 392], zmm16",
        "vmovupd [{p} + 456], zmm16",
    );

    /// The instructions measured: (name, function).
    pub type Probe = unsafe fn(u64, *mut f64);
    pub const PROBES: &[(&str, Probe)] = &[
        ("vaddpd zmm", t_vaddpd_zmm),
        ("vmulpd zmm", t_vmulpd_zmm),
        ("vfmadd231pd zmm", t_vfmadd231pd_zmm),
        ("vsqrtpd zmm", t_vsqrtpd_zmm),
        ("vdivpd zmm", t_vdivpd_zmm),
        ("vsqrtps ymm", t_vsqrtps_ymm),
        ("vdivps ymm", t_vdivps_ymm),
        ("vsqrtps zmm", t_vsqrtps_zmm),
        ("vdivps zmm", t_vdivps_zmm),
        ("vrsqrt14pd zmm", t_vrsqrt14pd_zmm),
        ("vcvtpd2ps ymm, zmm", t_vcvtpd2ps_zmm),
        ("vcvtps2pd zmm, ymm", t_vcvtps2pd_ymm),
        ("vcmppd k, zmm", t_vcmppd_zmm),
        ("vpcmpeqb k, xmm", t_vpcmpeqb_xmm),
        ("load zmm", t_load_zmm),
        ("store zmm", t_store_zmm),
        ("load zmm, 2 lines", t_load_split),
        ("store zmm, 2 lines", t_store_split),
        ("6 loads + 2 stores", t_mix),
    ];
}

#[cfg(target_arch = "x86_64")]
fn main() {
    use std::time::Instant;
    // The probes enable AVX-512 F, BW, VL and DQ, all of which `Isa::avx512` checks
    // (`solver::isa`'s tests compare the lists).
    if pdstudy::solver::Isa::avx512().is_none() {
        println!("limits: this CPU lacks the features of the AVX-512 kernels; nothing measured");
        return;
    }
    let n = 20_000_000u64;
    let best = |f: &dyn Fn()| {
        (0..5)
            .map(|_| {
                let t = Instant::now();
                f();
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let hz = 8.0 * n as f64 / best(&|| x86::clock_chain(n));
    println!("core clock (dependent adds): {:.3} GHz", hz / 1e9);
    let mut buf = vec![1.0f64; 80];
    let p = buf.as_mut_ptr();
    for (name, f) in x86::PROBES {
        // SAFETY: `Isa::avx512` checked above; `buf` holds the 520 bytes the stores write.
        let t = best(&|| unsafe { f(n, p) });
        println!(
            "{name:20} {:6.2} cycles per instruction",
            t * hz / (8.0 * n as f64)
        );
    }
}

#[cfg(not(target_arch = "x86_64"))]
fn main() {
    println!("limits: x86-64 only; nothing measured");
}
