"""Tests of the files fibrenet writes: their declared layout, ParaView's readers."""
