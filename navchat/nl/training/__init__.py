"""Training the translator: generated commands, datasets, the training loop, evaluation."""
