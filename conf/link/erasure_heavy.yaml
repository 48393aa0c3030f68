# @package env.link
# Half the delivered blocks lost (the link study's heavier erasure).
model: erasure
p: 0.5
