#!/usr/bin/env python3
"""A Cosserat rod beside the modal model: examples/cantilever.cpp's horizontal section, in PyElastica.

    bash scripts/cosserat_cantilever.sh          (installs the pinned PyElastica into .venv, then this)
    python3 scripts/cosserat_cantilever.py CANTILEVER_CSV

The rod has the section's length, mass and bending stiffness (a solid cylinder of the section's
radius: density m / (pi r^2 L), E = 4 EI / (pi r^4), Poisson's ratio 0.5), is clamped at the origin
pointing along +x, and settles under gravity along -z (and the payload's weight at its tip) with
a damper on its rates (RateDamper below). Its tip sag is printed beside the modal model's from the CSV
the C++ example wrote, and a rod that has not settled fails the run.
"""

import csv
import math
import sys

import numpy as np
import elastica as ea

LENGTH, RADIUS, MASS, GRAVITY = 0.15, 0.0125, 0.05, 9.81


class Cantilever(ea.BaseSystemCollection, ea.Constraints, ea.Forcing, ea.Damping):
    pass


class RateDamper(ea.DamperBase):
    """Velocities and angular velocities times exp(-c dt) each step. PyElastica's AnalyticalLinearDamper
    scales the angular part by a slice's m / J, about 1 / r^2, which overdamps bending into a creep."""

    def __init__(self, damping_constant, time_step, **kwargs):
        super().__init__(**kwargs)
        self.factor = math.exp(-damping_constant * time_step)

    def dampen_rates(self, rod, time):
        rod.velocity_collection[:] *= self.factor
        rod.omega_collection[:] *= self.factor


def settle(EI, payload, elements=40):
    """The rod's tip sag (m) and its largest speed at the end (m/s)."""
    E = 4 * EI / (math.pi * RADIUS**4)
    density = MASS / (math.pi * RADIUS**2 * LENGTH)
    # The bending wave's speed sets the explicit step (PositionVerlet): a fraction of dx / sqrt(E / rho).
    dt = 0.05 * (LENGTH / elements) / math.sqrt(E / density)
    omega = 1.875**2 * math.sqrt(EI / (MASS / LENGTH * LENGTH**4))  # the first mode, rad/s
    duration = 30 / omega
    sim = Cantilever()
    rod = ea.CosseratRod.straight_rod(
        elements, np.zeros(3), np.array([1.0, 0.0, 0.0]), np.array([0.0, 0.0, 1.0]),
        LENGTH, RADIUS, density, youngs_modulus=E, shear_modulus=E / 3.0)
    sim.append(rod)
    sim.constrain(rod).using(ea.OneEndFixedBC, constrained_position_idx=(0,), constrained_director_idx=(0,))
    sim.add_forcing_to(rod).using(ea.GravityForces, acc_gravity=np.array([0.0, 0.0, -GRAVITY]))
    if payload > 0:
        sim.add_forcing_to(rod).using(ea.EndpointForces, np.zeros(3), np.array([0.0, 0.0, -payload * GRAVITY]),
                                      ramp_up_time=duration / 20)
    # Half of critical for the first mode: its amplitude falls as exp(-omega t / 2), by e^-15 at the end.
    sim.dampen(rod).using(RateDamper, damping_constant=omega, time_step=dt)
    sim.finalize()
    ea.integrate(ea.PositionVerlet(), sim, duration, int(duration / dt), progress_bar=False)
    tip = rod.position_collection[:, -1]
    return -tip[2], tip[0], float(np.abs(rod.velocity_collection).max())


def main():
    modal = {}
    if len(sys.argv) > 1:
        with open(sys.argv[1]) as f:
            modal = {row["case"]: row for row in csv.DictReader(f)}
    cases = [("stiff_weight", 0.375, 0.0), ("stiff_payload", 0.375, 0.05),
             ("prototype_weight", 0.00375, 0.0), ("prototype_payload", 0.00375, 0.05)]
    print(f"{'case':18} {'EI N m^2':>9} {'rod sag m':>11} {'rod reach m':>11} {'modal sag m':>11} {'modal/rod':>9}")
    settled = True
    for name, EI, payload in cases:
        sag, reach, speed = settle(EI, payload)
        settled = settled and speed < 1e-6
        row = modal.get(name)
        modal_sag = float(row["modal_sag"]) if row else float("nan")
        print(f"{name:18} {EI:9.4g} {sag:11.4e} {reach:11.4f} {modal_sag:11.4e} {modal_sag / sag:9.3f}"
              f"{'' if speed < 1e-6 else f'  (still moving: {speed:.1e} m/s)'}")
    return 0 if settled else 1


if __name__ == "__main__":
    sys.exit(main())
