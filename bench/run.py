"""``make bench``: every benchmark of bench/, one after the other."""

import rhs

if __name__ == "__main__":
    rhs.main()
