"""systems.boom.controllers.vdc."""
