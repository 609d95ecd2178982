"""PPO with the Mirror Symmetry Loss (Yu et al. 2018) and the Proximal Symmetry Loss
(Kasaei et al.), on cpgwalk's batched C++ environments."""
