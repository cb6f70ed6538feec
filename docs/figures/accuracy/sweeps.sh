#!/bin/sh
# The sweeps of docs/accuracy-vs-speed.md (run from the repository root).
M=./target/release/mpm
BAR=scenarios/verification/vibrating-bar.ron
COL=scenarios/verification/self-weight-column.ron
O=/tmp/accuracy
mkdir -p $O
sed 's/flip: 1.0, /transfer: Apic, /' $BAR > $O/vibrating-bar-apic.ron
sed 's/flip: 0.0, /transfer: Apic, /' $COL > $O/self-weight-column-apic.ron
S="--jobs 2"
$M study $BAR --vary 'mesh.cells=(27,1),(54,2),(108,4)' --vary solver.scheme=Usl,Musl --vary solver.volumetric=Element,NodalAverage --vary time.t_end=25.0 $S --out $O/bar-mesh-scheme
$M study $BAR --vary 'mesh.cells=(27,1),(54,2),(108,4)' --vary solver.scheme=Musl --vary solver.flip=1.0,0.99,0.0 --vary time.t_end=25.0 $S --out $O/bar-mesh-flip
$M study $O/vibrating-bar-apic.ron --vary 'mesh.cells=(27,1),(54,2),(108,4)' --vary solver.scheme=Musl --vary time.t_end=25.0 $S --out $O/bar-mesh-apic
$M study $BAR --vary 'bodies[0].fill=PerElement(1),PerElement(2),PerElement(3),PerElement(4)' --vary solver.scheme=Musl --vary time.t_end=25.0 $S --out $O/bar-fill
$M study $BAR --vary 'time.dt=Courant(0.4),Courant(0.2),Courant(0.1),Courant(0.05)' --vary solver.scheme=Musl --vary time.t_end=25.0 $S --out $O/bar-dt
$M study $COL --vary 'mesh.cells=(2,22),(4,44),(8,88)' --vary solver.volumetric=Element,NodalAverage $S --out $O/col-mesh
$M study $O/self-weight-column-apic.ron --vary 'mesh.cells=(2,22),(4,44),(8,88)' $S --out $O/col-mesh-apic
$M study $COL --vary solver.scheme=Usl,Musl --vary solver.flip=0.0,1.0 $S --out $O/col-scheme-flip
$M study $COL --vary 'bodies[0].fill=PerElement(1),PerElement(2),PerElement(3)' $S --out $O/col-fill
$M study $COL --vary 'time.dt=Courant(0.5),Courant(0.25),Courant(0.125)' $S --out $O/col-dt
# triangles against the grid of quads (docs/accuracy-vs-speed.md §Structured quadrilateral grid)
$M study $BAR --vary 'mesh.cells=(27,1),(54,2),(108,4)' --vary solver.scheme=Usl,Musl --vary 'mesh.elements=Triangles,Bilinear,Gimp(2)' --vary time.t_end=25.0 $S --out $O/bar-elements
$M study $COL --vary 'mesh.cells=(2,22),(4,44),(8,88)' --vary 'mesh.elements=Triangles,Bilinear,Gimp(2)' $S --out $O/col-elements
