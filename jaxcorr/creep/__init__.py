"""Rolling contact from first principles: Kalker's creep coefficients, steady FASTSIM, transient
(non-steady) FASTSIM, the rolling transfer functions that test the Carter/Barber model and its
dissipation-lag options, and their frequency-domain linearisation (docs/contact.md, docs/kalker.md)."""
