"""Half-car vehicle: the model, its exact simulation, wheel lift-off, road profiles, ride metrics (ISO 2631)."""
