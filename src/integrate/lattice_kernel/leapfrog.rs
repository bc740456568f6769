//! Kick and drift of the mobile rows of a column:
//! `v += kick (f - gamma v)`, then `u += dt v`, in this order of operations
//! and without fused multiply-add in both paths (the same bits as the
//! bond-list kernel's update). Removed atoms have no bonds and no velocity:
//! f = v = 0 keeps them still.

/// One column's rows (all slices of the same length).
pub(super) struct Rows<'a, T> {
    pub ux: &'a mut [T],
    pub uy: &'a mut [T],
    pub vx: &'a mut [T],
    pub vy: &'a mut [T],
    pub fx: &'a [T],
    pub fy: &'a [T],
}

/// The update of `r` with damping `g` in any float type, in a plain loop
/// (the compiler vectorises it): the path without AVX-512.
#[cfg(not(avx512))]
pub(super) fn kick_drift_scalar<T: super::real::Real>(r: Rows<T>, g: T, kick: T, dt: T) {
    for k in 0..r.ux.len() {
        let nvx = r.vx[k] + kick * (r.fx[k] - g * r.vx[k]);
        let nvy = r.vy[k] + kick * (r.fy[k] - g * r.vy[k]);
        r.vx[k] = nvx;
        r.vy[k] = nvy;
        r.ux[k] += dt * nvx;
        r.uy[k] += dt * nvy;
    }
}

/// The update of `r` with damping `g`.
pub(super) fn kick_drift(r: Rows<f64>, g: f64, kick: f64, dt: f64) {
    let n = r.ux.len();
    assert!([r.uy.len(), r.vx.len(), r.vy.len(), r.fx.len(), r.fy.len()]
        .iter()
        .all(|&l| l == n));
    #[cfg(avx512)]
    // SAFETY: AVX-512 F is enabled for the whole build (cfg); lanes stay
    // below n, in bounds of every slice by the assert.
    unsafe {
        use std::arch::x86_64::*;
        let (g, kick, dt) = (_mm512_set1_pd(g), _mm512_set1_pd(kick), _mm512_set1_pd(dt));
        let mut k = 0;
        while k < n {
            let m: __mmask8 = if n - k >= 8 {
                0xff
            } else {
                ((1u32 << (n - k)) - 1) as u8
            };
            for (u, v, f) in [(&mut *r.ux, &mut *r.vx, r.fx), (&mut *r.uy, &mut *r.vy, r.fy)] {
                let (pu, pv) = (u.as_mut_ptr().add(k), v.as_mut_ptr().add(k));
                let vk = _mm512_maskz_loadu_pd(m, pv);
                let fk = _mm512_maskz_loadu_pd(m, f.as_ptr().add(k));
                let nv = _mm512_add_pd(vk, _mm512_mul_pd(kick, _mm512_sub_pd(fk, _mm512_mul_pd(g, vk))));
                _mm512_mask_storeu_pd(pv, m, nv);
                let uk = _mm512_maskz_loadu_pd(m, pu);
                _mm512_mask_storeu_pd(pu, m, _mm512_add_pd(uk, _mm512_mul_pd(dt, nv)));
            }
            k += 8;
        }
    }
    #[cfg(not(avx512))]
    kick_drift_scalar(r, g, kick, dt);
}

/// The update of `r` in f32: sixteen lanes with AVX-512, else the plain loop.
pub(super) fn kick_drift_f32(r: Rows<f32>, g: f32, kick: f32, dt: f32) {
    let n = r.ux.len();
    assert!([r.uy.len(), r.vx.len(), r.vy.len(), r.fx.len(), r.fy.len()]
        .iter()
        .all(|&l| l == n));
    #[cfg(avx512)]
    // SAFETY: AVX-512 F is enabled for the whole build (cfg); lanes stay
    // below n, in bounds of every slice by the assert.
    unsafe {
        use std::arch::x86_64::*;
        let (g, kick, dt) = (_mm512_set1_ps(g), _mm512_set1_ps(kick), _mm512_set1_ps(dt));
        let mut k = 0;
        while k < n {
            let m: __mmask16 = if n - k >= 16 {
                0xffff
            } else {
                ((1u32 << (n - k)) - 1) as u16
            };
            for (u, v, f) in [(&mut *r.ux, &mut *r.vx, r.fx), (&mut *r.uy, &mut *r.vy, r.fy)] {
                let (pu, pv) = (u.as_mut_ptr().add(k), v.as_mut_ptr().add(k));
                let vk = _mm512_maskz_loadu_ps(m, pv);
                let fk = _mm512_maskz_loadu_ps(m, f.as_ptr().add(k));
                let nv = _mm512_add_ps(vk, _mm512_mul_ps(kick, _mm512_sub_ps(fk, _mm512_mul_ps(g, vk))));
                _mm512_mask_storeu_ps(pv, m, nv);
                let uk = _mm512_maskz_loadu_ps(m, pu);
                _mm512_mask_storeu_ps(pu, m, _mm512_add_ps(uk, _mm512_mul_ps(dt, nv)));
            }
            k += 16;
        }
    }
    #[cfg(not(avx512))]
    kick_drift_scalar(r, g, kick, dt);
}
