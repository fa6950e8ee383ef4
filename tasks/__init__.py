"""dm_control suite tasks for the arenas (issue 4: not written yet)."""
