"""The reproduction of Quarta & Mengali: the paper's cases, its Figs. 1-4 and every number it states."""
