#!/usr/bin/env python3
"""The sleigh towing n trailers off the axle as a user's model file (stdout).

    python3 benches/peer/train_file.py 4 > /tmp/train4.rs
    omni derive /tmp/train4.rs --format json

The text is that of `omni::models::trains::sleigh_train(n)` (src/models/trains.rs): the
tractor is the Chaplygin sleigh (m, a, I), trailer i is hitched by a pin at distance b behind
the knife edge ahead and runs on its own knife edge at l behind the pin, its centre of mass at
c ahead of it (m_t, J); the kinematics by the hitch recursion, T written out per body. A peer
script only: it writes the input the issue-23 measurements (and docs/benchmarks.md's trains)
run omni on, and is never part of omni's build or tests.
"""
import sys

n=int(sys.argv[1])
def heading(i): 
    s="theta"
    for j in range(1,i+1): s+=f" - psi{j}"
    return s
def turning(i):
    s="dot(theta)"
    for j in range(1,i+1): s+=f" - dot(psi{j})"
    return s
coords=["x","y","theta"]+[f"psi{i}" for i in range(1,n+1)]
kin=["x = cos(theta)*v","y = sin(theta)*v","theta = omega"]
speed,turn="v","omega"; b="b"
for i in range(1,n+1):
    ns=f"(cos(psi{i})*({speed}) + {b}*sin(psi{i})*({turn}))"
    nt=f"(sin(psi{i})*({speed}) - {b}*cos(psi{i})*({turn}))/l"
    kin.append(f"psi{i} = {turn} - {nt}")
    speed,turn=ns,nt
energy=["m/2*((dot(x) - a*sin(theta)*dot(theta))^2 + (dot(y) + a*cos(theta)*dot(theta))^2)","I/2*dot(theta)^2"]
def arm(i,j):
    if j==i: return "(l - c)"
    if j==0: return "b"
    return "(b + l)"
for i in range(1,n+1):
    sq=["dot(x)^2 + dot(y)^2"]
    for j in range(0,i+1):
        h,w=heading(j),turning(j)
        sq.append(f"2*{arm(i,j)}*({w})*(dot(x)*sin({h}) - dot(y)*cos({h}))")
        sq.append(f"{arm(i,j)}^2*({w})^2")
        for k in range(j+1,i+1):
            between=" + ".join(f"psi{r}" for r in range(j+1,k+1))
            sq.append(f"2*{arm(i,j)}*{arm(i,k)}*({w})*({turning(k)})*cos({between})")
    energy.append(f"m_t/2*({' + '.join(sq)})")
    energy.append(f"J/2*({turning(i)})^2")
print(f'''#[derive(NonholonomicModel)]
#[model(
    name = "train-{n}",
    coordinates({", ".join(coords)}),
    pseudovelocities(v, omega),
    kinematics({", ".join(kin)}),
    kinetic_energy = {" + ".join(energy)},
)]
pub struct Train{n} {{
    #[param(positive)] pub m: f64,
    pub a: f64,
    #[param(symbol = "I", positive)] pub inertia: f64,
    #[param(positive)] pub b: f64,
    #[param(positive)] pub l: f64,
    #[param(positive)] pub m_t: f64,
    pub c: f64,
    #[param(symbol = "J", positive)] pub jt: f64,
}}''')
