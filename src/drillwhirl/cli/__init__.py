"""The ``drillwhirl`` command: a thin shell over the library (one module per command
group); bad input is one line ``error: ...`` on stderr and exit status 2."""
