"""Sensing: the source sensor, the navigation function and its log barrier, the online map, the collision monitor."""
