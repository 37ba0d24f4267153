"""systems.cart_arm.studies."""
