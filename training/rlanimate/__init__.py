"""RLAnimate: data-driven reinforcement learning for virtual character animation (training side)."""
