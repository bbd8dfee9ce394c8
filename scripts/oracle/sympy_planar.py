#!/usr/bin/env python3
"""SymPy's mechanics as an outside reference for sulky's planar bodies and joints.

Builds four kinematic trees independently of sulky with `sympy.physics.mechanics`
(reference frames turned by the joint angles, points located from them, `RigidBody` with its
central inertia, `Particle`, a Lagrangian and `LagrangesMethod`, damper forces and torques in
`forcelist`):

* cart-pendulum-tree   (models/examples/cart-pendulum-tree.yaml): a slider and a hinge; the
                       cart tethered by a spring and pushed by F(t), a uniform rod hanging
                       from it;
* double-pendulum-tree (models/examples/double-pendulum-tree.yaml): two uniform rods, a motor
                       torque tau(t) on the upper one, an elastic cord with a free length and a
                       damper along it from the lower rod's tip to a wall point;
* quarter-car-link     (models/examples/quarter-car-link.yaml): a chassis on a vertical slider,
                       a suspension arm hinged to it carrying the wheel, a coil-over between
                       the chassis and the arm (free length, damper along it), a vertical tyre
                       spring over the road r(t);
* sulky-planar         (models/sulky-planar.yaml): the sulky from the side, the axle rolling and
                       bouncing on its tyres, the frame pitching, tugs and back band to the
                       harness the horse lifts, the seat on its spring with the driver.

At 100 seeded random states per system (as scripts/oracle/sympy_lagrange.py: q and q' uniform
in [-2, 2], t in [0, 2]; the coil-over's ends never meet at any arm angle) it evaluates M(q) and f(q, q', t) (M q'' = f) with 30 digits and writes

    crates/mech/tests/data/sympy_planar.json

which `crates/mech/tests/suite/sympy_golden.rs` compares with sulky's derivation.

    python3 scripts/oracle/sympy_planar.py           # regenerate the file
    python3 scripts/oracle/sympy_planar.py --check   # exit 1 (with a diff) if it is out of date
"""

import pathlib
import random
import sys

import sympy as sp
from sympy.physics.mechanics import (LagrangesMethod, Lagrangian, Particle, RigidBody,
                                     dynamicsymbols, inertia)

import reference_file
import sympy_lagrange as base

ROOT = pathlib.Path(__file__).resolve().parents[2]
OUT = ROOT / "crates" / "mech" / "tests" / "data" / "sympy_planar.json"
SEED = 20261224
t = base.t
R = sp.Rational


def turned(n, name, angle):
    """A frame turned from N by `angle` about N.z, with its angular velocity."""
    a = n.orientnew(name, "Axis", [angle, n.z])
    a.set_ang_vel(n, angle.diff(t) * n.z)
    return a


def rod(name, centre, frame, mass, length):
    """A uniform rod: its central moment of inertia m·l²/12 about the plane's normal."""
    return RigidBody(name, centre, frame, mass, (inertia(frame, 0, 0, mass * length**2 / 12), centre))


def along_line(a, b, c, n):
    """The damper forces c·(d|a − b|/dt) pulling a toward b and b toward a."""
    d = a.pos_from(b)
    length = sp.sqrt(d.dot(d))
    unit = d / length
    rate = sp.diff(length, t)
    return [(a, -c * rate * unit), (b, c * rate * unit)]


def cart_pendulum_tree():
    M, m, l, k, g, F0, w = R(2), R(1, 2), R("0.8"), R(40), R("9.80665"), R(3), R("2.5")
    x, th = dynamicsymbols("x theta")
    n, o = base.frame()
    cart = base.at(o, "C", x * n.x, n)
    a = turned(n, "A", th)
    centre = base.at(cart, "G", -l / 2 * a.y, n)
    pc = Particle("cart", cart, M)
    body = rod("rod", centre, a, m, l)
    pc.potential_energy = k * x**2 / 2
    body.potential_energy = m * g * centre.pos_from(o).dot(n.y)
    force = F0 * sp.sin(w * t)
    lm = LagrangesMethod(Lagrangian(n, pc, body), [x, th], forcelist=[(cart, force * n.x)], frame=n)
    return {"name": "cart-pendulum-tree", "model": "examples/cart-pendulum-tree.yaml",
            "coordinates": ["x", "theta"], "inputs": ["F"], "method": lm, "q": [x, th]}


def double_pendulum_tree():
    m1, m2, l1, l2, g = R(1), R(7, 10), R(1), R("0.8"), R("9.80665")
    k, L0, c, wx, wy, T0, w = R(25), R("0.9"), R("0.4"), R("1.2"), R("-0.5"), R(2), R("1.5")
    th1, th2 = dynamicsymbols("th1 th2")
    n, o = base.frame()
    a1, a2 = turned(n, "A1", th1), turned(n, "A2", th2)
    g1 = base.at(o, "G1", -l1 / 2 * a1.y, n)
    elbow = base.at(o, "E", -l1 * a1.y, n)
    g2 = base.at(elbow, "G2", -l2 / 2 * a2.y, n)
    tip = base.at(elbow, "P", -l2 * a2.y, n)
    wall = o.locatenew("W", wx * n.x + wy * n.y)
    wall.set_vel(n, 0)
    upper, lower = rod("upper", g1, a1, m1, l1), rod("lower", g2, a2, m2, l2)
    cord = tip.pos_from(wall)
    upper.potential_energy = m1 * g * g1.pos_from(o).dot(n.y)
    lower.potential_energy = (m2 * g * g2.pos_from(o).dot(n.y)
                              + k * (sp.sqrt(cord.dot(cord)) - L0) ** 2 / 2)
    tau = T0 * sp.sin(w * t)
    forces = [(a1, tau * n.z)] + along_line(tip, wall, c, n)
    lm = LagrangesMethod(Lagrangian(n, upper, lower), [th1, th2], forcelist=forces, frame=n)
    return {"name": "double-pendulum-tree", "model": "examples/double-pendulum-tree.yaml",
            "coordinates": ["th1", "th2"], "inputs": ["tau"], "method": lm, "q": [th1, th2]}


def quarter_car_link():
    ms, mu, ma, la = R(300), R(40), R(8), R("0.45")
    ks, L0, cs, kt = R(35000), R("0.478"), R(1800), R(180000)
    top_x, top_y, seat_x, g = R("0.30"), R("0.35"), R("0.30"), R("9.80665")
    h, v, L = R("0.02"), R(10), R(5)
    zs, phi = dynamicsymbols("zs phi")
    n, o = base.frame()
    chassis = base.at(o, "C", zs * n.y, n)
    a = turned(n, "A", phi)
    top = base.at(chassis, "T", top_x * n.x + top_y * n.y, n)
    seat = base.at(chassis, "S", seat_x * a.x, n)
    hub = base.at(chassis, "H", la * a.x, n)
    centre = base.at(chassis, "G", la / 2 * a.x, n)
    body = Particle("chassis", chassis, ms)
    arm = rod("arm", centre, a, ma, la)
    wheel = Particle("wheel", hub, mu)
    road = h * sp.sin(2 * sp.pi * v * t / L)
    coil = top.pos_from(seat)
    body.potential_energy = (ms * g * chassis.pos_from(o).dot(n.y)
                             + ks * (sp.sqrt(coil.dot(coil)) - L0) ** 2 / 2)
    arm.potential_energy = ma * g * centre.pos_from(o).dot(n.y)
    wheel.potential_energy = (mu * g * hub.pos_from(o).dot(n.y)
                              + kt * (hub.pos_from(o).dot(n.y) - road) ** 2 / 2)
    forces = along_line(top, seat, cs, n)
    lm = LagrangesMethod(Lagrangian(n, body, arm, wheel), [zs, phi], forcelist=forces, frame=n)
    return {"name": "quarter-car-link", "model": "examples/quarter-car-link.yaml",
            "coordinates": ["zs", "phi"], "inputs": ["r"], "method": lm, "q": [zs, phi]}


def sulky_planar():
    """models/sulky-planar.yaml: the thesis's numbers in SI (as sulky converts them) and the
    assumed ones, the harness lifted by -X*sin(w*t)."""
    lb, ft, inch, lbf = R("0.45359237"), R("0.3048"), R("0.0254"), R("4.4482216152605")
    m_frame, i_wheels, r_wheel = R("52.5") * lb, R("2.966") * lb * ft**2, 14 * inch
    k_h, c_h = 2 * 4200 * lbf / ft, 2 * 1200 * lbf / ft
    X, w, g = R("0.409") * ft, R("23.72"), R("9.80665")
    m_wheels, kt, ct, i_frame = R(6), R(150000), R(150), R("9.6")
    fx, fy, ls, beta = R("0.6"), R("0.1"), R("2.2"), R("0.21")
    sx, sy, m_seat, k_seat, c_seat = R("-0.15"), R("0.45"), R(3), R(20000), R(800)
    m_driver, dh = R(70), R("0.35")
    x, y, th, zs = dynamicsymbols("x y theta zs")
    n, o = base.frame()
    axle = base.at(o, "A", x * n.x + y * n.y, n)
    f = turned(n, "F", th)
    centre = base.at(axle, "G", fx * f.x + fy * f.y, n)
    harness = base.at(axle, "H", ls * sp.cos(beta) * f.x + ls * sp.sin(beta) * f.y, n)
    mount = base.at(axle, "M", sx * f.x + sy * f.y, n)
    seat = base.at(mount, "S", zs * f.y, n)
    driver = base.at(seat, "D", dh * f.y, n)
    lift = -X * sp.sin(w * t)
    hx, hy = ls * sp.cos(beta), ls * sp.sin(beta) + lift
    frame = RigidBody("frame", centre, f, m_frame, (inertia(f, 0, 0, i_frame), centre))
    parts = [Particle("axle", axle, m_wheels), frame, Particle("seat", seat, m_seat),
             Particle("driver", driver, m_driver)]
    height = lambda p: p.pos_from(o).dot(n.y)  # noqa: E731
    hp = harness.pos_from(o)
    parts[0].potential_energy = (m_wheels * g * height(axle) + kt * height(axle) ** 2 / 2
                                 + k_h * (hp.dot(n.x) - hx) ** 2 / 2
                                 + k_h * (hp.dot(n.y) - hy) ** 2 / 2 + k_seat * zs**2 / 2)
    frame.potential_energy = m_frame * g * height(centre)
    parts[2].potential_energy = m_seat * g * height(seat)
    parts[3].potential_energy = m_driver * g * height(driver)
    # The wheels roll without slip: their spin adds I*(x'/R)^2/2.
    lagrangian = Lagrangian(n, *parts) + i_wheels * (x.diff(t) / r_wheel) ** 2 / 2
    hv = harness.vel(n)
    forces = [(axle, -ct * y.diff(t) * n.y),
              (harness, -c_h * hv.dot(n.x) * n.x - c_h * (hv.dot(n.y) - lift.diff(t)) * n.y),
              (seat, -c_seat * zs.diff(t) * f.y), (mount, c_seat * zs.diff(t) * f.y)]
    lm = LagrangesMethod(lagrangian, [x, y, th, zs], forcelist=forces, frame=n)
    return {"name": "sulky-planar", "model": "sulky-planar.yaml",
            "coordinates": ["x", "y", "theta", "zs"], "inputs": ["lift"], "method": lm,
            "q": [x, y, th, zs]}


def document():
    rng = random.Random(SEED)
    out = ["{",
           '"generator":"scripts/oracle/sympy_planar.py",',
           f'"sympy":"{sp.__version__}",',
           f'"seed":{SEED},',
           f'"digits":{base.DIGITS},',
           '"convention":"M(q) q\'\' = f(q, q\', t): LagrangesMethod.mass_matrix and .forcing",',
           '"systems":[']
    systems = [cart_pendulum_tree(), double_pendulum_tree(), quarter_car_link(), sulky_planar()]
    for i, spec in enumerate(systems):
        names = lambda xs: "[" + ",".join(f'"{x}"' for x in xs) + "]"  # noqa: E731
        out.append(f'{{"name":"{spec["name"]}","model":"{spec["model"]}",'
                   f'"coordinates":{names(spec["coordinates"])},"inputs":{names(spec["inputs"])},'
                   '"states":[')
        lines = base.system_lines(spec, rng)
        out.extend(line + ("," if j + 1 < len(lines) else "") for j, line in enumerate(lines))
        out.append("]}" + ("," if i + 1 < len(systems) else ""))
    out.append("]")
    out.append("}")
    return "\n".join(out) + "\n"


def main():
    return reference_file.run(__doc__.splitlines()[0], OUT, document,
                              f"{4 * base.STATES} states of 4 planar systems", f"SymPy {sp.__version__}")


if __name__ == "__main__":
    sys.exit(main())
