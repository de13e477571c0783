"""Pipeline stages: extraction, half-car ride, drain, sweeps, validation, findings, coupled CFD/half-car run."""
