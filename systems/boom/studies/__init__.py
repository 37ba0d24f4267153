"""systems.boom.studies."""
