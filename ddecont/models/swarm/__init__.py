"""The delay-coupled swarm of Hindes et al. (Eq. 1): states, derivation, characteristic functions."""
