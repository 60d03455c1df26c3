"""Flight control: effector allocation (:mod:`.allocation`)."""
