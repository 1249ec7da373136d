# Validation studies (label "validation"); heavy ones also carry "slow".
