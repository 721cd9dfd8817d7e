"""The reproduction report: figures (Fig. 2, 6, 7, 8), media and the self-contained HTML."""
