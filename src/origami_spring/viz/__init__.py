"""Pictures: static renders, animations and curve plots (matplotlib, loaded on first use)."""
