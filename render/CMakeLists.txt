# The OSMesa renderer arrives with issue 5; it will read immutable world snapshots.
