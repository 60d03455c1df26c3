"""Flight control: effector allocation (:mod:`.allocation`) and stability augmentation
(:mod:`.augmentation`)."""
