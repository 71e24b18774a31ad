#!/usr/bin/env python
"""PySPH peer run of undex's 1D Sod shock tube with the *classic* SPH equations.

Written for PySPH 1.0b2 (see run_pysph_sod.sh for the install). It uses PySPH's
basic equations, not one of its gas-dynamics schemes, so that the comparison with
undex is like for like:

  density   ContinuityEquation  dρ_i/dt = Σ m_j v_ij·∇W_ij        (or --density summation)
  viscosity MonaghanArtificialViscosity, α = 1, β = 10, η² = 0.01 h_ij² (PySPH's EPS)
  momentum  wc.basic.MomentumEquation (its own Π switched off: α = β = 0)
            dv_i/dt = −Σ m_j (p_i/ρ_i² + p_j/ρ_j²) ∇W_ij
  energy    ClassicEnergy below: de_i/dt = ½ Σ m_j (p_i/ρ_i² + p_j/ρ_j² + Π_ij) v_ij·∇W_ij
            (PySPH 1.0b2 has no stand-alone form of it; see the note at the class)
  EOS       gas_dynamics.basic.IdealGasEOS, γ = 1.4
  kernel    CubicSpline(dim=1), support 2h; every pair term uses h_ij = ½(h_i + h_j)
  time      LeapFrogIntegrator + LeapFrogStep: drift ½dt, one force evaluation,
            kick v, ρ, e by dt, drift ½dt (drift-kick-drift; the rates at x^{n+½} see
            v^n), fixed dt = 1e-4, 1500 steps to t = 0.15
  walls     DomainManager mirror at x = ±0.5 (as PySPH's own sod_shocktube.py)

`--eqs m92` swaps the momentum/viscosity/energy trio for PySPH's single
gas_dynamics.basic.Monaghan92Accelerations, which is the same algebra in one equation
(a cross-check, and a slightly leaner pair loop).

Prints N, steps, the wall time of the solver loop alone (compilation and setup are
excluded), particle-steps/s, the L1 density error against the exact Riemann solution
and whether the run stayed stable. Threads: `--openmp` with OMP_NUM_THREADS set.
"""
import os, shutil, sys, tempfile, time  # noqa: E401

import numpy as np

from compyle.config import get_config
from pysph.base.kernels import CubicSpline
from pysph.base.nnps import DomainManager
from pysph.base.utils import get_particle_array
from pysph.solver.application import Application
from pysph.solver.solver import Solver
from pysph.sph.equation import Equation, Group
from pysph.sph.basic_equations import (ContinuityEquation, SummationDensity,
                                       MonaghanArtificialViscosity)
from pysph.sph.wc.basic import MomentumEquation
from pysph.sph.gas_dynamics.basic import (IdealGasEOS, ADKEUpdateGhostProps,
                                          Monaghan92Accelerations)
from pysph.sph.integrator import LeapFrogIntegrator
from pysph.sph.integrator_step import LeapFrogStep

GAMMA = 1.4
ALPHA, BETA = 1.0, 10.0
LEFT = (1.0, 0.0, 1.0)       # rho, u, p
RIGHT = (0.125, 0.0, 0.1)
DT, STEPS = 1e-4, 1500


# --------------------------------------------------------------------------
# Exact Riemann solver for the ideal gas (Toro, ch. 4).
# --------------------------------------------------------------------------
def _f(p, rho, pk, ck):
    """Toro's f_K(p) and its derivative: shock branch if p > p_K, else rarefaction."""
    if p > pk:
        a, b = 2.0 / ((GAMMA + 1) * rho), (GAMMA - 1) / (GAMMA + 1) * pk
        q = np.sqrt(a / (p + b))
        return (p - pk) * q, q * (1.0 - 0.5 * (p - pk) / (p + b))
    r = p / pk
    f = 2 * ck / (GAMMA - 1) * (r ** ((GAMMA - 1) / (2 * GAMMA)) - 1.0)
    return f, r ** (-(GAMMA + 1) / (2 * GAMMA)) / (rho * ck)


def star_state(left=LEFT, right=RIGHT):
    (rl, ul, pl), (rr, ur, pr) = left, right
    cl, cr = np.sqrt(GAMMA * pl / rl), np.sqrt(GAMMA * pr / rr)
    # Two-rarefaction guess (Toro 4.46) converges in a few Newton steps.
    z = (GAMMA - 1) / (2 * GAMMA)
    p = ((cl + cr - 0.5 * (GAMMA - 1) * (ur - ul)) /
         (cl / pl ** z + cr / pr ** z)) ** (1 / z)
    for _ in range(50):
        fl, dl = _f(p, rl, pl, cl)
        fr, dr = _f(p, rr, pr, cr)
        p_new = max(p - (fl + fr + ur - ul) / (dl + dr), 1e-12)
        converged = abs(p_new - p) < 1e-14 * (p_new + p)
        p = p_new
        if converged:
            break
    fl, _ = _f(p, rl, pl, cl)
    fr, _ = _f(p, rr, pr, cr)
    return p, 0.5 * (ul + ur) + 0.5 * (fr - fl)


def exact_density(x, t, x0=0.0, left=LEFT, right=RIGHT):
    """Density of the exact solution at points x and time t > 0."""
    (rl, ul, pl), (rr, ur, pr) = left, right
    cl, cr = np.sqrt(GAMMA * pl / rl), np.sqrt(GAMMA * pr / rr)
    ps, us = star_state(left, right)
    g1, g2 = (GAMMA - 1) / (GAMMA + 1), (GAMMA - 1) / (2 * GAMMA)
    rho = np.empty_like(x)
    for k, s in enumerate((x - x0) / t):
        if s <= us:                                   # left of the contact
            if ps > pl:                               # left shock
                sl = ul - cl * np.sqrt((GAMMA + 1) / (2 * GAMMA) * ps / pl + g2)
                rho[k] = rl if s < sl else rl * (ps / pl + g1) / (g1 * ps / pl + 1)
            else:                                     # left rarefaction
                cs = cl * (ps / pl) ** g2
                if s < ul - cl:
                    rho[k] = rl
                elif s > us - cs:
                    rho[k] = rl * (ps / pl) ** (1 / GAMMA)
                else:
                    rho[k] = rl * (2 / (GAMMA + 1) + g1 / cl * (ul - s)) ** (2 / (GAMMA - 1))
        else:                                         # right of the contact
            if ps > pr:                               # right shock
                sr = ur + cr * np.sqrt((GAMMA + 1) / (2 * GAMMA) * ps / pr + g2)
                rho[k] = rr if s > sr else rr * (ps / pr + g1) / (g1 * ps / pr + 1)
            else:                                     # right rarefaction
                cs = cr * (ps / pr) ** g2
                if s > ur + cr:
                    rho[k] = rr
                elif s < us + cs:
                    rho[k] = rr * (ps / pr) ** (1 / GAMMA)
                else:
                    rho[k] = rr * (2 / (GAMMA + 1) - g1 / cr * (ur - s)) ** (2 / (GAMMA - 1))
    return rho


# --------------------------------------------------------------------------
# The classic energy equation. PySPH 1.0b2 has it only fused with the momentum
# equation (gas_dynamics.basic.Monaghan92Accelerations); the look-alike
# solid_mech.basic.EnergyEquationWithStress drops the v_ij·∇W factor. Π_ij is built
# exactly as in MonaghanArtificialViscosity (same HIJ, EPS, RHOIJ1 symbols).
# --------------------------------------------------------------------------
class ClassicEnergy(Equation):
    def __init__(self, dest, sources, alpha=ALPHA, beta=BETA):
        self.alpha, self.beta = alpha, beta
        super(ClassicEnergy, self).__init__(dest, sources)

    def initialize(self, d_idx, d_ae):
        d_ae[d_idx] = 0.0

    def loop(self, d_idx, s_idx, d_rho, s_rho, d_p, s_p, d_cs, s_cs, d_ae, s_m,
             VIJ, XIJ, DWIJ, HIJ, R2IJ, RHOIJ1, EPS):
        vijdotxij = VIJ[0] * XIJ[0] + VIJ[1] * XIJ[1] + VIJ[2] * XIJ[2]
        piij = 0.0
        if vijdotxij < 0:
            muij = HIJ * vijdotxij / (R2IJ + EPS)
            cij = 0.5 * (d_cs[d_idx] + s_cs[s_idx])
            piij = (-self.alpha * cij * muij + self.beta * muij * muij) * RHOIJ1
        pij = (d_p[d_idx] / (d_rho[d_idx] * d_rho[d_idx]) +
               s_p[s_idx] / (s_rho[s_idx] * s_rho[s_idx]))
        vijdotdwij = VIJ[0] * DWIJ[0] + VIJ[1] * DWIJ[1] + VIJ[2] * DWIJ[2]
        d_ae[d_idx] += 0.5 * s_m[s_idx] * (pij + piij) * vijdotdwij


class ClassicSod(Application):
    def add_user_options(self, group):
        group.add_argument("--nl", type=int, default=2560,
                           help="particles on the left (right gets nl/8: equal mass)")
        group.add_argument("--hdx", type=float, default=1.5, help="h / dx")
        group.add_argument("--h-mode", choices=["const-right", "local"],
                           default="const-right",
                           help="const-right: h = hdx*dx_r everywhere (PySPH's "
                           "shocktube_setup); local: h = hdx*dx_l | hdx*dx_r")
        group.add_argument("--density", choices=["continuity", "summation"],
                           default="continuity")
        group.add_argument("--eqs", choices=["split", "m92"], default="split",
                           help="split: MonaghanArtificialViscosity + wc MomentumEquation"
                           " + ClassicEnergy; m92: Monaghan92Accelerations")

    def consume_user_options(self):
        # Equal masses: dx_r / dx_l = rho_l / rho_r = 8, so nr = nl / 8.
        self.nl = self.options.nl
        self.nr = int(round(self.nl * RIGHT[0] / LEFT[0]))
        self.dxl, self.dxr = 0.5 / self.nl, 0.5 / self.nr

    def create_particles(self):
        o = self.options
        xl = -0.5 + (np.arange(self.nl) + 0.5) * self.dxl   # cell centres
        xr = (np.arange(self.nr) + 0.5) * self.dxr
        x = np.concatenate([xl, xr])
        right = x > 0
        rho = np.where(right, RIGHT[0], LEFT[0])
        p = np.where(right, RIGHT[2], LEFT[2])
        dx = np.where(right, self.dxr, self.dxl)
        m = rho * dx                                          # = 1/(2 nl) for all
        h = o.hdx * (np.full_like(x, self.dxr) if o.h_mode == "const-right" else dx)
        e = p / ((GAMMA - 1) * rho)
        fluid = get_particle_array(
            name="fluid", x=x, m=m, h=h, rho=rho, p=p, e=e,
            cs=np.sqrt(GAMMA * p / rho),
            additional_props=["arho", "ae", "ax", "ay", "az", "dt_cfl", "dt_force"])
        # orig_idx: the real particle a mirror ghost was copied from; also our id.
        fluid.add_property("orig_idx", type="int")
        fluid.orig_idx[:] = np.arange(len(x))
        return [fluid]

    def create_domain(self):
        return DomainManager(xmin=-0.5, xmax=0.5, mirror_in_x=True, n_layers=2)

    def create_solver(self):
        integrator = LeapFrogIntegrator(fluid=LeapFrogStep())
        return Solver(kernel=CubicSpline(dim=1), dim=1, integrator=integrator,
                      dt=DT, tf=DT * STEPS, adaptive_timestep=False,
                      pfreq=10 ** 9)

    def create_equations(self):
        o = self.options
        eqs = []
        if o.density == "summation":
            eqs.append(Group(equations=[SummationDensity("fluid", ["fluid"])]))
        # p, c on the real particles, then copied to the mirror ghosts (ghosts' ρ, e
        # were copied when they were made, but their p, c must follow ρ, e).
        eqs.append(Group(equations=[IdealGasEOS("fluid", None, gamma=GAMMA)]))
        eqs.append(Group(equations=[ADKEUpdateGhostProps("fluid", None, dim=1)],
                         real=False))
        rates = []
        if o.density == "continuity":
            rates.append(ContinuityEquation("fluid", ["fluid"]))
        if o.eqs == "split":
            rates += [MonaghanArtificialViscosity("fluid", ["fluid"],
                                                  alpha=ALPHA, beta=BETA),
                      # c0 only feeds dt_cfl (unused at fixed dt); α = β = 0 because
                      # MonaghanArtificialViscosity above adds Π.
                      MomentumEquation("fluid", ["fluid"], c0=1.0, alpha=0.0, beta=0.0),
                      ClassicEnergy("fluid", ["fluid"])]
        else:
            rates.append(Monaghan92Accelerations("fluid", ["fluid"],
                                                 alpha=ALPHA, beta=BETA))
        eqs.append(Group(equations=rates))
        return eqs


def main():
    argv = sys.argv[1:]
    # Keep PySPH quiet, write no output files, and put its log in a temp dir.
    outdir = tempfile.mkdtemp(prefix="pysph_sod_")
    argv += ["-q", "--disable-output", "-d", outdir]
    app = ClassicSod(fname="pysph_sod")
    app.setup(argv)                     # parses, builds and compiles: not timed
    o = app.options
    fluid = app.particles[0]
    nreal = int(np.sum(fluid.tag == 0))

    # Track the smallest density and the first right particle (index nl), where the
    # contact instability shows first (microseconds a step, against milliseconds).
    # Stop at the first rho <= 0 or NaN: PySPH's NNPS segfaults on NaN positions.
    track = {"min_rho": np.inf, "first_right_min": np.inf, "failed_at": None}

    def watch(solver):
        real = fluid.tag == 0
        rmin = float(np.min(fluid.rho[real]))
        track["min_rho"] = min(track["min_rho"], rmin)
        track["first_right_min"] = min(track["first_right_min"],
                                       float(fluid.rho[app.nl]))
        if not (rmin > 0 and np.all(np.isfinite(fluid.x[real]))):
            track["failed_at"] = solver.count + 1
            solver.max_steps = solver.count     # the loop ends after this step
    app.solver.add_post_step_callback(watch)

    t0 = time.perf_counter()
    app.solver.solve(show_progress=False)
    wall = time.perf_counter() - t0
    shutil.rmtree(outdir, ignore_errors=True)
    steps, t = app.solver.count, app.solver.t

    real = fluid.tag == 0
    x, rho, idx = fluid.x[real], fluid.rho[real], fluid.orig_idx[real]
    rho_ex = exact_density(x, t)
    l1 = float(np.mean(np.abs(rho - rho_ex)))
    finite = bool(np.all(np.isfinite(rho)) and np.all(np.isfinite(fluid.e[real])))
    first_right = rho[idx == app.nl]
    ps, us = star_state()
    stable = finite and track["min_rho"] > 0 and track["failed_at"] is None
    # `--openmp` is compyle's own flag (PySPH's parser only has --no-openmp), so ask
    # compyle's config whether the generated code was built with OpenMP.
    omp = bool(get_config().use_openmp)
    threads = os.environ.get("OMP_NUM_THREADS", "all cores") if omp else "1 (serial)"

    print("PySPH classic Sod: h-mode=%s hdx=%g density=%s eqs=%s openmp=%s threads=%s"
          % (o.h_mode, o.hdx, o.density, o.eqs, omp, threads))
    print("exact star state: p* = %.5f  u* = %.5f" % (ps, us))
    print("N = %d  steps = %d  t = %.4f" % (nreal, steps, t))
    print("wall_time_s = %.3f  particle_steps_per_s = %.4e"
          % (wall, nreal * steps / wall))
    print("L1(rho) = %.4e" % l1)
    print("min rho over run = %.4g  first right particle rho: min %.4g, final %.4g "
          "(exact %.4g)" % (track["min_rho"], track["first_right_min"],
                            first_right[0], exact_density(x[idx == app.nl], t)[0]))
    print("stable = %s (finite=%s, min rho > 0)%s" % (
        stable, finite, "" if stable else
        "  UNSTABLE: stopped at step %s, L1 above is at that time"
        % track["failed_at"]))
    if os.environ.get("PYSPH_SOD_DUMP"):
        np.savez(os.environ["PYSPH_SOD_DUMP"], x=x, rho=rho, rho_exact=rho_ex,
                 u=fluid.u[real], e=fluid.e[real], p=fluid.p[real])
    return 0 if stable else 1


if __name__ == "__main__":
    sys.exit(main())
