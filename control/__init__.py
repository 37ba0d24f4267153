"""Controllers (plain numpy/scipy, no MuJoCo): seed-004 cart-arm controllers (``control.cart_arm_*``)."""
