"""Reference steps of one mode, eta'' + 2 sigma eta' + omega^2 eta = f0 + f1 tau, by mpmath's
matrix exponential of the augmented 4 x 4 system at 50 digits; tests/modal.rs compares
`ModeStep::new` with them. Regenerate with `python3 tests/data/mode_steps.py > tests/data/mode_steps.csv`
(needs mpmath)."""
from mpmath import mp, mpf, matrix, expm

mp.dps = 50
print("omega,zeta,h,phi11,phi12,phi21,phi22,hold0_eta,hold0_deta,hold1_eta,hold1_deta")
cases = [
    (omega, zeta, h)
    for omega in ["0.3", "51.5", "922", "32383"]
    for zeta in ["0", "0.05", "0.7", "0.999999", "1", "1.000001", "1.5", "20", "1000"]
    for h in ["1e-5", "1e-4", "1e-3", "1e-2", "0.1"]
]
# Steps just past a quarter, a half and a whole period of lightly damped modes, where cos(omega h),
# 1 - cos and sin pass through zero and their half-angle forms must not cancel.
for omega in ["51.5", "922", "32383"]:
    for zeta in ["0", "1e-4", "0.05"]:
        for k in [1, 2, 4]:
            # the double nearest, written so that it parses back to itself, and taken exactly
            h = float(mp.pi * k / (2 * mpf(omega)) * (1 + mpf("1e-7")))
            cases.append((omega, zeta, repr(h)))
if True:
    for omega, zeta, h in cases:
            w, z, hh = mpf(omega), mpf(zeta), mpf(float(h))
            s = z * w
            a = matrix([[0, 1, 0, 0], [-w * w, -2 * s, 1, 0], [0, 0, 0, 1], [0, 0, 0, 0]]) * hh
            e = expm(a)
            vals = [e[0, 0], e[0, 1], e[1, 0], e[1, 1], e[0, 2], e[1, 2], e[0, 3], e[1, 3]]
            print(",".join([omega, zeta, h] + [mp.nstr(v, 20, min_fixed=0, max_fixed=0) for v in vals]))
