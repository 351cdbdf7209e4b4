//! Adaptive Dormand–Prince 8(5,3) integration with dense output (being written).
