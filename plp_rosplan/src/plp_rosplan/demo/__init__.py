"""The main job: the service-robot coffee delivery, from PLP files to a delivered cup."""
