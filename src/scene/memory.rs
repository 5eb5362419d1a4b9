//! What a run needs of this machine's memory, and what the machine has.

/// Peak memory (bytes) of a run of `particles` particles: state, neighbour list, bonds
/// and scratch. Measured peak resident size is about 250 B per particle beyond a few MB
/// (`/usr/bin/time -f %M hvi-dem run` on 22k and 88k particles); this rounds up to 600 B.
pub fn memory_estimate(particles: f64) -> f64 {
    600.0 * particles + 8e6
}

/// Memory available for a run (bytes): `MemAvailable` from /proc/meminfo, or 8 GB where
/// that cannot be read.
pub(super) fn available_memory() -> f64 {
    std::fs::read_to_string("/proc/meminfo")
        .ok()
        .and_then(|s| {
            s.lines()
                .find(|l| l.starts_with("MemAvailable:"))
                .and_then(|l| l.split_whitespace().nth(1))
                .and_then(|kb| kb.parse::<f64>().ok())
        })
        .map_or(8e9, |kb| kb * 1024.0)
}
