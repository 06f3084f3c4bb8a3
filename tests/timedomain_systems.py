"""Small systems shared by the time-domain tests."""

import dataclasses

import jaxcorr as jc


def validation_system(beam="euler", layers=2, tractive_ratio=0.5, **track):
    """The BR rail and Table 1 wheel on a continuous, well-damped (viscous) pad-sleeper-ballast support:
    waves decay by >= 6 dB/m at 300-1500 Hz, so a 5 m margin keeps the rail ends out of the results."""
    s = jc.load_preset("grassie_br_concrete")
    r = s.rail
    rail = jc.Rail(r.youngs_modulus, r.poisson_ratio, r.mass_per_length, r.second_moment)
    fields = dict(
        pad_stiffness=280e6,
        pad_damping=200e3,
        sleeper_mass=110.0,
        ballast_stiffness=100e6,
        ballast_damping=80e3,
        spacing=0.7,
        beam=beam,
        layers=layers,
    )
    fields.update(track)
    fields.setdefault("rail", rail)
    t = jc.ContinuousTrack(**fields)
    return jc.replace(dataclasses.replace(s, track=t), {"contact.tractive_ratio": tractive_ratio})


def surface_system(beam="euler"):
    """[`validation_system`] with the running surface's longitudinal motion (`model.rail_longitudinal =
    "surface"`): the BR preset's head height and longitudinal pad stiffness, and a heavy viscous longitudinal
    pad damping (3e5 N s/m per support, our choice) so that the rail's axial waves decay by 4-6 dB/m at
    300-1500 Hz and a 5 m margin keeps the rail ends out, as the vertical support's damping does."""
    s = validation_system(beam, pad_longitudinal_stiffness=20e6, pad_longitudinal_damping=3e5)
    rail = dataclasses.replace(s.track.rail, head_height=0.085)
    s = dataclasses.replace(s, track=dataclasses.replace(s.track, rail=rail))
    return jc.replace(s, {"model.rail_longitudinal": "surface"})
