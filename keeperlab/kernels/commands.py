"""Body commands as a player sends them: a ``float64[3]`` of (kind, first, second argument).

| kind   | first argument       | second argument |
|--------|----------------------|-----------------|
| DASH   | power [-100, 100]    | direction, deg relative to the body |
| TURN   | moment, deg          | - |
| KICK   | power [0, 100]       | direction, deg relative to the body |
| CATCH  | direction, deg relative to the body | - |
| TACKLE | direction, deg relative to the body | - |
"""

NONE, DASH, TURN, KICK, CATCH, TACKLE = 0, 1, 2, 3, 4, 5
