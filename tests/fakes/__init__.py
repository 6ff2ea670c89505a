"""Fakes of the systems outside FRAME, speaking their real protocols on loopback."""
