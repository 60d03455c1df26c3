"""What the potential-flow fidelities (vortex lattice, panel method) share: compressibility,
the z image plane, the Trefftz plane, flow sensitivities, mesh counts and the viscous
correction."""
