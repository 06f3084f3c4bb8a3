"""Time-domain vertical–longitudinal simulation: a finite modal rail on the supports of the receptance
library ([`track`][jaxcorr.timedomain.track]), a wheel with vertical and rotational degrees of freedom
([`wheels`][jaxcorr.timedomain.wheels]; one or several at fixed offsets), nonlinear Hertz contact with loss of
contact and saturating creep ([`contact`][jaxcorr.timedomain.contact]; Kalker's FASTSIM on the patch, steady
or transient, with the wear of each strip across the rail: [`patch`][jaxcorr.timedomain.patch]), RK4 in a
checkpointed `lax.scan` ([`integrate`][jaxcorr.timedomain.integrate]), wear and the wear iteration loop
([`wear`][jaxcorr.timedomain.wear]), the roughness forecast over years by that loop
([`forecast`][jaxcorr.timedomain.forecast]), the validation of the linear model
([`validate`][jaxcorr.timedomain.validate]), and the self-excited oscillation of the wheel's rotation
([`selfexcited`][jaxcorr.timedomain.selfexcited])."""

from .contact import CREEP_LAWS, creep_force, hertz_constant, normal_force
from .forecast import TimeDomainForecast, roughness_forecast
from .integrate import Plan, Record, State, initial_state, make_plan, mechanical_energy, run_from, simulate
from .patch import FASTSIM_LAWS
from .selfexcited import (
    KickedPass,
    OnsetComparison,
    Oscillation,
    fit_oscillation,
    kicked_pass,
    onset_comparison,
)
from .track import ModalTrack, frf, modal_track, residual_compliance
from .validate import (
    Nonlinearity,
    Validation,
    contact_loss_amplitude,
    convected_response,
    harmonic,
    moving_bogie_response,
    moving_receptance,
    nonlinearity,
    smeared,
    steady_linear,
    validation_table,
)
from .wear import Iteration, iterate, line_depth, multisine, rail_depth, spectrum, wear_depth

__all__ = [
    "CREEP_LAWS",
    "FASTSIM_LAWS",
    "creep_force",
    "hertz_constant",
    "normal_force",
    "Plan",
    "Record",
    "State",
    "initial_state",
    "make_plan",
    "mechanical_energy",
    "run_from",
    "simulate",
    "ModalTrack",
    "frf",
    "modal_track",
    "residual_compliance",
    "Nonlinearity",
    "Validation",
    "contact_loss_amplitude",
    "convected_response",
    "harmonic",
    "moving_receptance",
    "nonlinearity",
    "smeared",
    "steady_linear",
    "validation_table",
    "Iteration",
    "iterate",
    "line_depth",
    "multisine",
    "spectrum",
    "wear_depth",
    "moving_bogie_response",
    "rail_depth",
    "KickedPass",
    "OnsetComparison",
    "Oscillation",
    "fit_oscillation",
    "kicked_pass",
    "onset_comparison",
    "TimeDomainForecast",
    "roughness_forecast",
]
