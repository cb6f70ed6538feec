#!/bin/sh
# The axisymmetric silo sweep of docs/accuracy-vs-speed.md §Silos (run from
# the repository root): the shipped file cut to 0.6 s, the flow rate over
# 0.2-0.6 s, single-threaded runs.
M=${M:-./target/release/mpm}
A=scenarios/axisym-discharge.ron
O=${O:-/tmp/accuracy}
mkdir -p $O
J="--jobs ${JOBS:-1} --threads-per-run 1"
CUT="--vary time.t_end=0.6 --vary silo.mean_over=(0.2,0.6)"
sed 's/flip: 1.0, /transfer: Apic, /' $A > $O/axisym-discharge-apic.ron
$M study $A --vary solver.flip=1.0,0.99 $CUT $J --out $O/axisym-flip
$M study $O/axisym-discharge-apic.ron $CUT $J --out $O/axisym-apic
