#!/usr/bin/env python3
"""Write the LAMMPS and LIGGGHTS inputs of the peer benchmark (standard library only).

The problem is the one described in bench/data/README.md (granflow's
settled reference bed) and SPEC.md section 2: the settled reference bed, particles only,
shaken at f = 55 Hz, Gamma = 11 with the walls still and the vibration applied as a
time-dependent gravity in the box frame,

    g_z(t) = -g - A w^2 sin(w t),   w = 2 pi f,   A = Gamma g / w^2,

linear spring-dashpot contacts with tangential history (Cundall-Strack), normal
damping as a fixed rate gamma_n (LAMMPS units: F_damp = m_eff gamma_n v_n), no
tangential dashpot, six flat walls at the box faces with the same contact law,
velocity Verlet (fix nve/sphere).

Usage:
    python3 make_inputs.py --out /tmp/granflow-peers [--steps 10000] [--dt 2.08e-6] ...

Writes OUT/in.lammps and OUT/in.liggghts. Every parameter is written once, as a
variable at the top of each input, with a comment saying where it comes from.
"""

import argparse
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
# The repository's own copy of the bed (bench/data/), unpacked by
# bench/unpack_bed.sh into the build folder (run_peers.sh does that first).
DEFAULT_FIXTURE = os.path.normpath(os.path.join(HERE, "..", "..", "build", "bench", "bed_settled.data"))


def read_header(path):
    """Box bounds, atom count and atom-type count from a LAMMPS data file header."""
    box = {}
    natoms = ntypes = None
    with open(path) as fh:
        next(fh)  # first line is a free comment
        for line in fh:
            s = line.split("#")[0].strip()
            if not s:
                continue
            w = s.split()
            if w[-1] == "atoms" and len(w) == 2:
                natoms = int(w[0])
            elif w[-2:] == ["atom", "types"]:
                ntypes = int(w[0])
            elif len(w) == 4 and w[2].endswith("lo") and w[3].endswith("hi"):
                box[w[2][0]] = (float(w[0]), float(w[1]))
            elif s[0].isalpha():  # first section keyword (Atoms, Masses, ...)
                break
    if natoms is None or ntypes is None or set(box) != {"x", "y", "z"}:
        sys.exit("make_inputs.py: cannot read the header of %s" % path)
    return natoms, ntypes, box


def params_block(a, natoms, ntypes, box, fixture):
    """(name, value, comment) for every variable, in the order they are written."""
    src = "bench/data/README.md"
    rows = [
        ("fixture", fixture, "settled reference bed, %d particles (%s)" % (natoms, src)),
        ("nsteps", a.steps, "number of steps timed (%s: 10,000)" % src),
        ("dt", a.dt, "time step [s] (SPEC.md s.2: 2.08e-6 s)"),
        ("g", a.g, "gravity [m/s^2]"),
        ("f", a.f, "vibration frequency [Hz] (%s: 55 Hz)" % src),
        ("Gamma", a.Gamma, "dimensionless peak acceleration A w^2/g (%s: 11)" % src),
        ("kn", a.kn, "normal spring [N/m] (SPEC.md s.2: 20 N/m)"),
        ("kt", a.kt, "tangential spring [N/m] (SPEC.md s.2: 6.425 N/m = (2/7) kn "
                     "(pi^2+ln^2 beta0)/(pi^2+ln^2 e))"),
        ("gamman", a.gamman, "normal damping rate [1/s], F = m_eff gamman v_n "
                             "(%s: 2288.955, e = 0.97 for two mean particles)" % src),
        ("gammat", a.gammat, "tangential damping rate [1/s] (%s: no tangential dashpot)" % src),
        ("mu", a.mu, "Coulomb friction coefficient, pairs and walls (SPEC.md s.2: 0.1)"),
        ("skin", a.skin, "neighbour skin [m] (%s: 20 um)" % src),
        ("thevery", a.thermo, "thermo (mean bed height) output interval [steps]"),
    ]
    for d in "xyz":
        rows.append((d + "lo", repr(box[d][0]), "wall at the low %s box face [m] (fixture header)" % d))
        rows.append((d + "hi", repr(box[d][1]), "wall at the high %s box face [m] (fixture header)" % d))
    return rows


def write_vars(out, rows, comment="#"):
    width = max(len(n) for n, _, _ in rows)
    for name, value, why in rows:
        if name == "fixture":
            out.append("variable %-*s string %s   %s %s" % (width, name, value, comment, why))
        else:
            out.append("variable %-*s equal  %s   %s %s" % (width, name, value, comment, why))


def gz_line(a):
    """The box-frame gravity. The default is the phase of the shared figures'
    comparison (granflow's box at phase pi, the bed first pressed on the floor);
    --phase P is the box z = A sin(w t + P), whose frame feels
    g_z = -g + A w^2 sin(w t + P) (P = pi: the default, written as before)."""
    if a.phase is None:
        return "variable gz equal -v_g-v_A*v_w*v_w*sin(v_w*time)"
    return ("variable phase equal %r   # the box's phase [rad] (granflow's vibrating_box phase)\n"
            "variable gz equal -v_g+v_A*v_w*v_w*sin(v_w*time+v_phase)" % a.phase)


def integrate_and_report(o):
    """The lines both peers share from the integrator to the run: the same
    integrator, time step, thermo output (the mean height every code's run is
    compared by) and run length."""
    o.append("fix integ all nve/sphere   # velocity Verlet, translation + rotation")
    o.append("timestep ${dt}")
    o.append("")
    o.append("compute zbar all reduce ave z   # mean bed height, compared across codes")
    o.append("thermo_style custom step time atoms c_zbar ke")
    o.append("thermo_modify norm no")
    o.append("thermo_modify format float %.10g")
    o.append("thermo ${thevery}")
    o.append("")
    o.append("run ${nsteps}")
    o.append("")
    o.append("variable zend equal c_zbar")


def lammps_input(a, rows, ntypes):
    o = []
    o.append("# granflow peer benchmark: LAMMPS (Debian 29 Sep 2021) input, written by bench/peers/make_inputs.py")
    o.append("# Do not edit: regenerate with make_inputs.py. All parameters are the variables below.")
    o.append("")
    write_vars(o, rows)
    o.append("variable procgrid string \"%s\"   # MPI grid (processors): split in x only, the bed fills z 0-7 mm of 12 mm" % a.procgrid)
    o.append("")
    o.append("# derived: w = 2 pi f, A = Gamma g / w^2")
    o.append("variable w  equal 2.0*PI*v_f")
    o.append("variable A  equal v_Gamma*v_g/(v_w*v_w)")
    o.append("# box-frame gravity g_z(t) = -g - A w^2 sin(w t); 'time' is the simulation time, 0 at the start")
    o.append("# (read_data leaves the step at 0). fix gravity evaluates an equal-style magnitude every step, in")
    o.append("# post_force, i.e. at t_(n+1) for the force on x_(n+1): the right time for velocity Verlet.")
    o.append(gz_line(a))
    o.append("")
    o.append("units       si")
    o.append("atom_style  sphere")
    o.append("boundary    f f f")
    o.append("newton      %s   # Newton's third law across ranks (LAMMPS default: on)" % a.newton)
    o.append("processors  ${procgrid}")
    o.append("comm_modify vel yes   # granular pairs need ghost velocities")
    if a.sort:
        o.append("atom_modify sort %s   # spatial sort: every N steps, bin size (LAMMPS default: 1000 0.0)" % a.sort)
    o.append("read_data   ${fixture}")
    o.append("reset_timestep 0")
    o.append("")
    o.append("# neighbour list: skin, check every step (rebuild once any particle moved skin/2)")
    o.append("neighbor     ${skin} %s" % a.neigh)
    o.append("neigh_modify delay 0 every 1 check yes")
    o.append("")
    o.append("# contacts: pair gran/hooke/history Kn Kt gamma_n gamma_t xmu dampflag")
    o.append("#   F_n = kn delta - m_eff gamman v_n;  F_t = -kt xi (history, truncated at mu |F_n|)")
    o.append("#   dampflag 0 = no tangential damping (gamma_t is 0 anyway)")
    o.append("pair_style  gran/hooke/history ${kn} ${kt} ${gamman} ${gammat} ${mu} 0")
    o.append("pair_coeff  * *")
    o.append("")
    o.append("# six still walls at the box faces, same law (wall m_eff = particle mass)")
    o.append("fix wx all wall/gran hooke/history ${kn} ${kt} ${gamman} ${gammat} ${mu} 0 xplane ${xlo} ${xhi}")
    o.append("fix wy all wall/gran hooke/history ${kn} ${kt} ${gamman} ${gammat} ${mu} 0 yplane ${ylo} ${yhi}")
    o.append("fix wz all wall/gran hooke/history ${kn} ${kt} ${gamman} ${gammat} ${mu} 0 zplane ${zlo} ${zhi}")
    o.append("")
    o.append("# vibration: time-dependent gravity (fix gravity accepts an equal-style variable magnitude in this")
    o.append("# version); direction +z with the signed magnitude g_z(t)")
    o.append("fix grav all gravity v_gz vector 0 0 1")
    o.append("")
    integrate_and_report(o)
    o.append("print \"GRANFLOW_PEER mean_z_end=${zend} atoms_end=$(atoms)\"")
    return "\n".join(o) + "\n"


def liggghts_input(a, rows, ntypes):
    def pair_matrix(var):
        return str(ntypes) + " " + " ".join(["${%s}" % var] * (ntypes * ntypes))
    o = []
    o.append("# granflow peer benchmark: LIGGGHTS 3.8.0 (Debian) input, written by bench/peers/make_inputs.py")
    o.append("# Do not edit: regenerate with make_inputs.py. All parameters are the variables below.")
    o.append("")
    write_vars(o, rows)
    o.append("variable procgrid string \"%s\"   # MPI grid (processors): split in x only, the bed fills z 0-7 mm of 12 mm" % a.procgrid)
    o.append("")
    o.append("# derived: w = 2 pi f, A = Gamma g / w^2")
    o.append("variable w  equal 2.0*PI*v_f")
    o.append("variable A  equal v_Gamma*v_g/(v_w*v_w)")
    o.append("# box-frame gravity g_z(t) = -g - A w^2 sin(w t) (see in.lammps; same fix gravity semantics)")
    o.append(gz_line(a))
    o.append("")
    o.append("units       si")
    o.append("atom_style  granular   # = sphere: id type diameter density x y z")
    o.append("atom_modify map array")
    if a.sort:
        o.append("atom_modify sort %s   # spatial sort: every N steps, bin size (default: 1000 0.0)" % a.sort)
    o.append("boundary    f f f")
    o.append("newton      off        # LIGGGHTS granular pair styles require newton off")
    o.append("processors  ${procgrid}")
    o.append("communicate single vel yes")
    o.append("read_data   ${fixture}")
    o.append("reset_timestep 0")
    o.append("")
    o.append("neighbor     ${skin} bin")
    o.append("neigh_modify delay 0 every 1 check yes")
    o.append("")
    o.append("# material properties for model hooke/stiffness (all type pairs equal; walls use type 1)")
    o.append("# absolute_damping off (default): damping force = m_eff * gamman * v_n, as LAMMPS gran/hooke")
    o.append("fix m1 all property/global kn peratomtypepair %s" % pair_matrix("kn"))
    o.append("fix m2 all property/global kt peratomtypepair %s" % pair_matrix("kt"))
    o.append("fix m3 all property/global gamman peratomtypepair %s" % pair_matrix("gamman"))
    o.append("fix m4 all property/global gammat peratomtypepair %s" % pair_matrix("gammat"))
    o.append("fix m5 all property/global coefficientFriction peratomtypepair %s" % pair_matrix("mu"))
    o.append("")
    o.append("pair_style gran model hooke/stiffness tangential history tangential_damping off")
    o.append("pair_coeff * *")
    o.append("")
    o.append("# six still primitive walls at the box faces, same law")
    for d in "xyz":
        for s in ("lo", "hi"):
            o.append("fix w%s%s all wall/gran model hooke/stiffness tangential history "
                     "primitive type 1 %splane ${%s%s} tangential_damping off" % (d, s, d, d, s))
    o.append("")
    o.append("fix grav all gravity v_gz vector 0 0 1")
    integrate_and_report(o)
    o.append("variable nend equal atoms")
    o.append("print \"GRANFLOW_PEER mean_z_end=${zend} atoms_end=${nend}\"")
    return "\n".join(o) + "\n"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--out", default="/tmp/granflow-peers", help="output folder")
    p.add_argument("--fixture", default=DEFAULT_FIXTURE, help="LAMMPS data file (atom_style sphere)")
    p.add_argument("--steps", type=int, default=10000)
    p.add_argument("--dt", type=float, default=2.08e-6)
    p.add_argument("--f", type=float, default=55.0, help="vibration frequency [Hz]")
    p.add_argument("--Gamma", type=float, default=11.0, help="A w^2 / g")
    p.add_argument("--g", type=float, default=9.81)
    p.add_argument("--kn", type=float, default=20.0)
    p.add_argument("--kt", type=float, default=6.425)
    p.add_argument("--mu", type=float, default=0.1)
    p.add_argument("--gamman", type=float, default=2288.955)
    p.add_argument("--gammat", type=float, default=0.0)
    p.add_argument("--skin", type=float, default=20e-6)
    p.add_argument("--thermo", type=int, default=1000, help="thermo interval [steps]")
    p.add_argument("--procgrid", default="* 1 1", help="LAMMPS 'processors' grid")
    p.add_argument("--phase", type=float, default=None,
                   help="the box's phase [rad]: g_z = -g + A w^2 sin(w t + phase) (default: pi, "
                        "written as -g - A w^2 sin(w t))")
    # Settings that change the speed, not the physics (bench/peers/find_fastest.sh tries them)
    p.add_argument("--newton", choices=("on", "off"), default="on",
                   help="LAMMPS newton setting (LIGGGHTS's granular pairs need off, always written)")
    p.add_argument("--sort", default="", help="atom_modify sort 'N binsize' (empty: the code's default, 1000 0.0)")
    p.add_argument("--neigh", choices=("bin", "multi"), default="bin",
                   help="LAMMPS neighbour style (LIGGGHTS: bin always)")
    a = p.parse_args()

    fixture = os.path.abspath(a.fixture)
    if not os.path.isfile(fixture):
        sys.exit("make_inputs.py: no bed file %s (--fixture FILE; the default is made by "
                 "`bash bench/unpack_bed.sh`)" % fixture)
    natoms, ntypes, box = read_header(fixture)
    rows = params_block(a, natoms, ntypes, box, fixture)
    os.makedirs(a.out, exist_ok=True)
    for name, text in (("in.lammps", lammps_input(a, rows, ntypes)),
                       ("in.liggghts", liggghts_input(a, rows, ntypes))):
        with open(os.path.join(a.out, name), "w") as fh:
            fh.write(text)
    print("make_inputs.py: wrote %s/in.lammps and in.liggghts (%d particles, %d types, %d steps)"
          % (a.out, natoms, ntypes, a.steps))


if __name__ == "__main__":
    main()
