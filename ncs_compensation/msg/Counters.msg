# A node's counters (everything received, dropped by reason, held, missed), published periodically
# and once more at shutdown, so that nothing is lost unaccounted.
Header header
string node              # fully qualified node name
uint64 session           # the node's session id (plant or controller), 0 if it has none
string[] names           # counter names, e.g. "accepted", "dropped_older"
uint64[] values          # same length as names
