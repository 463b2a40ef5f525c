"""Moved: benchmarks/ensemblekit is the studies package (studies/studies: `import studies.<module>`,
the command `studies`)."""

raise ImportError(
    "benchmarks/ensemblekit moved: import studies.<module> (studies/studies), command `studies`"
)
