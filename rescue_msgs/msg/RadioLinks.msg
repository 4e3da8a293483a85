# All radio links of the team at one instant.
Header header
RadioLink[] links
