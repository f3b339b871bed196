# Physics (Bullet), rendering (OSMesa) and campaigns. Filled in by the physics issues.
