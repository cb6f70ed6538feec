#!/bin/sh
# The plane and axisymmetric silo sweeps of docs/accuracy-vs-speed.md
# §Silos (run from the repository root). Every run is cut to 1 s of
# discharge, the flow rate averaged over 0.5-1.0 s (the plane silo) or
# 0.2-0.6 s (the axisymmetric one), single-threaded runs.
M=${M:-./target/release/mpm}
P=scenarios/plane-discharge-dp.ron
A=scenarios/axisym-discharge.ron
O=${O:-/tmp/accuracy}
mkdir -p $O
J="--jobs ${JOBS:-1} --threads-per-run 1"
CUT="--vary time.t_end=1.0 --vary silo.mean_over=(0.5,1.0)"
sed 's/flip: 1.0, /transfer: Apic, /' $P > $O/plane-discharge-dp-apic.ron
sed 's/flip: 1.0, /transfer: Apic, /' $A > $O/axisym-discharge-apic.ron
# the mesh across the outlet (0.4 m wide): 4, 6, 8.5, 12, 17, 24 elements
$M study $P --vary silo.size=0.094,0.0665,0.047,0.0333,0.0235,0.0166 $CUT $J --out $O/silo-mesh
# the options at the seed's mesh, one at a time from the shipped settings
$M study $P --vary solver.scheme=Usl,Musl --vary solver.flip=1.0,0.99,0.9 $CUT $J --out $O/silo-scheme-flip
$M study $O/plane-discharge-dp-apic.ron $CUT $J --vary solver.scheme=Musl --out $O/silo-apic
$M study $P --vary solver.volumetric=Element,NodalAverage $CUT $J --out $O/silo-volumetric
$M study $P --vary 'silo.fill.fill=PerElement(1),PerElement(2),PerElement(3)' $CUT $J --out $O/silo-fill
$M study $P --vary 'time.dt=Fixed(2.5e-4),Fixed(1.25e-4),Fixed(6.25e-5)' $CUT $J --out $O/silo-dt
$M study $P --vary 'solver.mass=Lumped,NearlyConsistent(alpha: 0.5, iterations: 3)' $CUT $J --out $O/silo-mass
