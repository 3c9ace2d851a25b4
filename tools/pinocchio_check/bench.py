#!/usr/bin/env python3
"""Time Pinocchio's RNEA, CRBA, ABA and generalized gravity on the models of Exoforge's dynamics
bench, for a same-session speed reference.

The models are ``bench_models/leg3.urdf`` (3-joint sagittal leg, gravity (0, -9.81, 0)) and
``bench_models/chain7.urdf`` (7-joint spatial chain, gravity (0, 0, -9.81)), written to match
``crates/exoforge-core/benches/dynamics.rs`` (``sagittal_leg``, ``seven_joint_chain``); the state
is the bench's: q_i = 0.3 + 0.1 i, q̇_i = -1 + 0.4 i, q̈_i = 2 - 0.7 i (rad, rad/s, rad/s²).

Every figure is the median over ``--repeat`` batches of ``--number`` calls, in ns per call.
A call through the Python bindings costs more than the C++ algorithm: argument conversion
(NumPy → Eigen), the call itself and wrapping the result. That overhead is measured with the same
function on an empty model (``pin.Model()``: nq = nv = 0, no joint; the algorithm does nothing)
and reported alongside; "net" = raw − empty-model time, an estimate of the C++ time.

With ``--exoforge-criterion DIR`` (Exoforge's criterion output, e.g.
``$CARGO_TARGET_DIR/criterion`` after ``cargo bench -p exoforge-core --bench dynamics``) it also
prints Exoforge's median per call and the ratios Exoforge / Pinocchio (raw and net).
With ``--export-models DIR`` it only writes the two Pinocchio models (with the bench's gravity)
in Pinocchio's text serialisation, for the C++ timing (``bench.cpp``, ``bench_cpp.sh``).
With ``--values FILE`` it writes τ, H, G and ABA's q̈ at the bench state as CSV (the
correctness tie between the URDFs and the Rust bench models: the committed
``crates/exoforge-core/tests/data/pinocchio_bench_values.csv`` is checked by
``crates/exoforge-core/tests/dynamics_bench_models.rs``).

Usage: python3 bench.py [--number N] [--repeat R] [--exoforge-criterion DIR] [--values FILE]
       python3 bench.py --export-models DIR
"""

import argparse
import json
import os
import statistics
import sys
import timeit

import numpy as np
import pinocchio as pin

HERE = os.path.dirname(os.path.abspath(__file__))
MODELS = {
    "leg3": ("leg3.urdf", np.array([0.0, -9.81, 0.0])),
    "chain7": ("chain7.urdf", np.array([0.0, 0.0, -9.81])),
}
# Pinocchio call → Exoforge criterion benchmark id prefix.
ALGORITHMS = {
    "rnea": ("pin.rnea(model, data, q, v, a)", "rnea"),
    "crba": ("pin.crba(model, data, q)", "crba"),
    "gravity": ("pin.computeGeneralizedGravity(model, data, q)", "gravity"),
    "aba": ("pin.aba(model, data, q, v, a)", "forward_dynamics"),
}


def load(name):
    path, gravity = MODELS[name]
    model = pin.buildModelFromUrdf(os.path.join(HERE, "bench_models", path))
    model.gravity.linear = gravity
    return model


def export_model(model, path):
    """Writes the model as plain numbers for bench.cpp (the pip wheel ships neither urdfdom's
    headers for Pinocchio's C++ URDF parser nor its model serialisation): gravity, then per joint
    its parent, type (RX, RY, RZ or an unaligned axis), placement (rotation row-major,
    translation) and inertia (mass, lever, rotational inertia about the CoM row-major)."""
    with open(path, "w", encoding="utf-8") as f:
        f.write(" ".join(repr(float(x)) for x in model.gravity.linear) + "\n")
        f.write(f"{model.njoints - 1}\n")
        for j in range(1, model.njoints):
            joint = model.joints[j]
            kind = joint.shortname().replace("JointModel", "")
            if kind == "RevoluteUnaligned":
                axis = joint.extract().axis
            else:
                axis = {"RX": [1, 0, 0], "RY": [0, 1, 0], "RZ": [0, 0, 1]}[kind]
            placement = model.jointPlacements[j]
            inertia = model.inertias[j]
            numbers = (
                [model.parents[j]]
                + [float(a) for a in axis]
                + list(placement.rotation.flatten())
                + list(placement.translation)
                + [inertia.mass]
                + list(inertia.lever)
                + list(inertia.inertia.flatten())
            )
            f.write(kind + " " + " ".join(repr(float(x)) for x in numbers) + "\n")


def bench_state(n):
    i = np.arange(n, dtype=float)
    return 0.3 + 0.1 * i, -1.0 + 0.4 * i, 2.0 - 0.7 * i


def time_ns(stmt, model, number, repeat):
    data = model.createData()
    q, v, a = bench_state(model.nq)
    env = {"pin": pin, "model": model, "data": data, "q": q, "v": v, "a": a}
    timer = timeit.Timer(stmt, globals=env)
    timer.timeit(number // 10 + 1)  # warm-up
    return statistics.median(t / number * 1e9 for t in timer.repeat(repeat, number))


def criterion_median_ns(directory, bench_id):
    """Criterion's median of `bench_id` (its directory replaces "/" by "_")."""
    path = os.path.join(directory, bench_id.replace("/", "_"), "new", "estimates.json")
    try:
        with open(path, encoding="utf-8") as f:
            return json.load(f)["median"]["point_estimate"]
    except (OSError, KeyError, ValueError):
        return None


def value_rows(name, model):
    """(model, quantity, row, column, value) of τ = RNEA(q, q̇, q̈) (N·m), H(q) (kg·m², both
    triangles), G(q) (N·m) and ABA's q̈ for τ = q̈_bench (rad/s²) at the bench state."""
    data = model.createData()
    q, v, a = bench_state(model.nq)
    tau = pin.rnea(model, data, q, v, a).copy()
    h = pin.crba(model, data, q).copy()
    h = np.triu(h) + np.triu(h, 1).T  # Pinocchio fills the upper triangle only
    g = pin.computeGeneralizedGravity(model, data, q).copy()
    qdd = pin.aba(model, data, q, v, a).copy()
    for quantity, vector in (("tau_Nm", tau), ("gravity_Nm", g), ("aba_qdd_radps2", qdd)):
        for i, x in enumerate(vector):
            yield name, quantity, i, 0, x
    for i in range(model.nv):
        for j in range(model.nv):
            yield name, "mass_matrix_kgm2", i, j, h[i, j]


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--number", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--exoforge-criterion", metavar="DIR")
    parser.add_argument("--values", metavar="FILE")
    parser.add_argument("--export-models", metavar="DIR")
    args = parser.parse_args()

    if args.export_models:
        os.makedirs(args.export_models, exist_ok=True)
        for name in MODELS:
            export_model(load(name), os.path.join(args.export_models, f"{name}.txt"))
        return 0

    if args.values:
        with open(args.values, "w", encoding="utf-8") as f:
            f.write(f"# Pinocchio {pin.__version__}, tools/pinocchio_check/bench.py --values\n")
            f.write("model,quantity,row,column,value\n")
            for name in MODELS:
                for row in value_rows(name, load(name)):
                    f.write(",".join(str(x) for x in row[:4]) + f",{float(row[4])!r}\n")

    empty = pin.Model()
    print(f"Pinocchio {pin.__version__}, {args.repeat} × {args.number} calls, median ns per call")
    header = "model   algorithm  pin_raw_ns  pin_empty_model_ns  pin_net_ns"
    if args.exoforge_criterion:
        header += "  exoforge_ns  ratio_raw  ratio_net"
    print(header)
    for name in MODELS:
        model = load(name)
        for algorithm, (stmt, exo_id) in ALGORITHMS.items():
            raw = time_ns(stmt, model, args.number, args.repeat)
            overhead = time_ns(stmt, empty, args.number, args.repeat)
            net = raw - overhead
            line = f"{name:7} {algorithm:9} {raw:11.1f} {overhead:19.1f} {net:11.1f}"
            if args.exoforge_criterion:
                exo = criterion_median_ns(args.exoforge_criterion, f"{exo_id}/{name}")
                if exo is None:
                    line += "  (no criterion result)"
                else:
                    line += f" {exo:12.1f} {exo / raw:10.2f} {exo / net:10.2f}"
            print(line, flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())
